# Spatially varying attributes for samples/bracket.step: every number may be a formula in
# x, y, z (muparser syntax). See docs/attributes.md.
size: 4

faces:
  # First layer from a target y+ on a flat plate (White's correlation).
  - select: all
    layers:
      first: {yplus: 1, reynolds: 1e6, length: 60}
      count: 10
      ratio: 1.2
  # First layer growing with x, as in thesis Fig. 5.11; the count varies too (rounded).
  - select: [2, 3]
    layers:
      first: "0.005 + (abs(x)/60)^(1/5)*exp((abs(x)/60)^(1/5))/(50*e)"
      count: "8 + 4*abs(y)/60"
      total: 2
  # Adaptive law: the last layer is alpha times the local mesh size.
  - select: 4
    layers: {first: 0.02, count: 6, law: adaptive, alpha: 0.5}
  # Exponential law and a size that varies in space.
  - select: 6
    layers: {first: 0.03, count: 6, law: exponential}
    size: "1.5 + abs(z)/40"

edges:
  - select: all
    size: "3 + 0*x"
