# Attributes for samples/bracket.step (17 faces, 1 region). See docs/attributes.md.
# Try: galm attrib samples/bracket.step samples/bracket.yaml
#      galm mesh samples/bracket.step --attrib samples/bracket.yaml -o out/bracket.msh
size: 4                       # global mesh size (mm); galm mesh --size overrides it

faces:
  # Rules apply in order; a later rule overrides an earlier one on the faces it selects.
  - select: all
    layers: {first: 0.05, count: 8, total: 1.0, law: geometric}
  - select: [0, 1]            # face ids as `galm attrib` prints them
    layers: none
  - select: 5
    size: 1.5
    layers: {first: 0.02, ratio: 1.2, count: 10}
  - select: {inside: [-100, -100, -100, 100, 100, 100]}   # faces whose box lies inside
    size: 3

edges:
  - select: [0, 1, 2]
    size: 1.0

regions:
  - select: all
    size: 3.5

thickness:
  - select: all               # regions
    elements: 4
