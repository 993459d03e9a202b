#pragma once
/// \file Construct.h
/// Small models built in code (OCCT primitives), for tests, samples and examples.

#include <string>
#include <utility>
#include <vector>

#include "model/Model.h"

namespace galm::model {

/// An axis-aligned box [lo, hi]: 1 region, 6 faces, 12 edges, 8 vertices.
Model makeBox(const Vec3& lo, const Vec3& hi);

/// Two unit boxes [0,1]^3 and [1,2]x[0,1]^2 made conformal: 2 regions and 11 faces, one of
/// them (the face x = 1) an interface whose two uses bound different regions.
Model makeTwoBoxes();

/// The box [0,1]^3 with the square {x = 0.5, 0.25 <= y, z <= 0.75} embedded in it: both
/// uses of the square bound the box's region and its four edges are free edges.
Model makeBoxWithEmbeddedFace();

/// The box [lo, hi] cut at z = zSplit into two boxes made conformal: 2 regions, 11 faces,
/// the face z = zSplit between them (a plate on a block, when one of them is thin).
Model makeStackedBoxes(const Vec3& lo, const Vec3& hi, double zSplit);

/// A square tube (side `side`, wall `wall`, from z = 0 to `tubeHeight`) standing on a block
/// [0, side]^2 x [-blockHeight, 0], made conformal: 2 regions; the tube's foot (a side strip
/// of the thin tube) is the face between them, and the block's top inside the foot ends on
/// the tube's inner edges (a duct leaving the body it is welded to).
Model makeTubeOnBlock(double side, double wall, double tubeHeight, double blockHeight);

/// A round pipe (radii rInner < rOuter, from z = 0 to `height`) standing on the block
/// [-w, w]^2 x [-blockHeight, 0] (w = blockHalfWidth > rOuter), made conformal: the pipe's
/// foot is an annulus shared with the block, and its seam edges are circles.
Model makePipeOnBlock(double rInner, double rOuter, double height, double blockHalfWidth,
                      double blockHeight);

/// A cylinder of radius r and height h along +z from the origin (a periodic face).
Model makeCylinder(double r, double h);

/// A ring (a tube): the cylinder of radius rOuter minus the one of radius rInner, height h,
/// axis z from the origin. Both cylinders' seams lie in the half-plane y = 0, x > 0, unless
/// the inner one is turned by innerSeamDeg degrees about z (walls whose seams differ).
Model makeRing(double rInner, double rOuter, double h, double innerSeamDeg = 0.0);


/// The box [-h, h]^3 minus the ball of radius r at the origin (r < h): 1 region (the fluid
/// between them), the 6 box faces and the sphere's face(s). The first model with a closed,
/// smooth wall for boundary layers.
Model makeSphereInBox(double radius, double halfWidth);

/// The box [-h, h]^3 minus the cube [-a, a]^3 (a < h): 1 region, 12 faces. Seen from the
/// fluid every edge of the inner cube is convex (a wall that needs layer blends).
Model makeCubeInBox(double innerHalfWidth, double halfWidth);

/// Two regions, the boxes [-h, h]^2 x [-h, 0] and [-h, h]^2 x [0, h] sharing the interface
/// face z = 0, each with a vertical cylinder of `radius` through its centre cut out: a body
/// cut by a block interface (its wall is two faces, one in each region, meeting the
/// interface along a circle).
Model makeCylinderThroughStackedBoxes(double radius, double halfWidth);

/// Four regions, the boxes of [-h, h]^3 split by the planes x = 0 and z = 0, with a vertical
/// cylinder of `radius` through the centre cut out: a body cut by two block interfaces that
/// cross on it (a block-decomposed domain). The plane x = 0 holds the cylinder's axis, so its
/// walls meet it along straight lines, and at the two points where those lines cross the
/// circle of z = 0 the walls of all four regions meet both interfaces.
Model makeCylinderThroughBoxGrid(double radius, double halfWidth);

/// The fluid of the box [-h, h]^3 around a wing stub standing on its wall y = -h (a
/// symmetry plane): a NACA 0012 section of `chord` with a sharp trailing edge, centred on
/// x = 0, z = 0, extruded along +y by `span` from the wall; a flat tip.
Model makeWingStubOnWall(double chord, double span, double halfWidth);

/// A box [-h, h]^3 whose floor is two planar faces meeting along the line x = 0, z = -h:
/// the half x < 0 is flat, the half x > 0 turns up into the box by `creaseDeg` (the floor's
/// inside angle along the crease is 180 - creaseDeg; negative turns it down, outwards).
Model makeCreasedBox(double creaseDeg, double halfWidth);

/// A thick block with a thin web: an I-section (two flanges `flangeWidth` wide and
/// `flangeThickness` thick joined by a web `webThickness` thick and `webHeight` high)
/// extruded along +y by `length`; the web's mid-plane is x = 0, the bottom flange z in
/// [0, flangeThickness]. One region.
Model makeFlangedWeb(double flangeWidth, double flangeThickness, double webThickness,
                     double webHeight, double length);

/// An L-bracket: a leg `legThickness` thick and `legHeight` high standing on a thick base
/// (`baseWidth` by `baseHeight` in section), its outer face flush with the base's side
/// (x = 0, one model face), a fillet of `filletRadius` in the inner corner; the section
/// in the plane y = 0 is extruded along +y by `length`. One region.
Model makeFilletedLBracket(double baseWidth, double baseHeight, double legThickness,
                           double legHeight, double filletRadius, double length);

/// The fluid of the box [-h, h]^3 around a box standing on its floor: the inner box spans
/// [-a, a]^2 and z from the floor (-h) up to -h + innerHeight. The inner box's four sides
/// and top meet the floor along a square (a junction with the floor, issue 17's case).
Model makeBoxOnFloor(double innerHalfWidth, double innerHeight, double halfWidth);

/// The fluid of the box [-h, h]^3 around a cylinder of `radius` through its centre whose
/// axis is tilted by `tiltDeg` from z towards x: it pierces the floor and the top at
/// 90 - tiltDeg degrees (two elliptic junction edges). Throws unless it leaves through them.
Model makeCylinderThroughBox(double radius, double tiltDeg, double halfWidth);

/// The box [-h, h]^3 minus the cube [-a, a]^3 with a square notch of side `notch` cut along
/// y from its +x +z edge: 1 region, 14 faces. Seen from the fluid the notch's bottom edge
/// is concave (growth curves from its two faces converge), the others convex.
Model makeNotchedCubeInBox(double innerHalfWidth, double notch, double halfWidth);

/// The box [-h, h]^3 minus two boxes [-1 - g/2, -g/2] x [-0.5, 0.5]^2 and its mirror in
/// x = 0, `gap` g apart: 1 region, 18 faces. The faces x = -g/2 and x = g/2 face each
/// other across the gap (layers grown on both collide unless they fit).
Model makeTwoBoxesInBox(double gap, double halfWidth);

/// The box [-h, h]^3 minus the cube [-a, a]^3 with a recess cut into its top face z = a:
/// {|x| <= width/2, |y| <= length/2, z >= a - depth}. With length > 2a the recess is a slot
/// through the cube along y (1 region, 16 faces); shorter, a closed pocket (1 region, 17
/// faces). Seen from the fluid the recess's walls face each other across `width`.
Model makeRecessedCubeInBox(double innerHalfWidth, double width, double length, double depth,
                            double halfWidth);

/// The box [lo, hi] with its top face (z = hi.z) split into faces along the lines x = c for
/// c in topCuts, and its bottom face along x = c for c in bottomCuts: a slab whose two walls
/// are split into CAD faces differently. Each (xb, xt) of sideCuts splits the side face
/// y = lo.y along the slanted segment from (xb, lo.y, lo.z) to (xt, lo.y, hi.z): a model edge
/// across the thickness that no mesh edge swap may remove (12.2.3's unswappable diagonal).
Model makeSplitWallSlab(const Vec3& lo, const Vec3& hi, const std::vector<double>& topCuts,
                        const std::vector<double>& bottomCuts,
                        const std::vector<std::pair<double, double>>& sideCuts = {});

/// The box [-h, h]^3 minus the ball of radius r centred at (0, 0, -h + gap + r): the sphere
/// is `gap` from the bottom face z = -h. 1 region, the 6 box faces and the sphere's.
Model makeSphereNearWall(double radius, double gap, double halfWidth);

/// A box casting (issue 18): the box [0, length] x [0, width] x [0, height] hollowed from
/// its top, leaving walls and a floor `wall` thick, with a boss in each inner vertical
/// corner: a cylinder of `bossRadius` about the corner line, from the floor to the top. 1
/// region: thin walls and floor, thick bosses and corners. Throws unless the bosses fit.
Model makeBossedBox(double length, double width, double height, double wall, double bossRadius);

/// A thick block with a thin rib on top (issue 18's end sections): the block [0, length] x
/// [0, width] x [0, height] and the rib [0, length] x [(width - rib) / 2, (width + rib) / 2] x
/// [height, height + ribHeight], fused. The rib ends flush with the block's ends, so each
/// end is one T-shaped planar face with the rib's end section in it. 1 region. Throws
/// unless 0 < rib < width and the sizes are positive.
Model makeRibbedBlock(double length, double width, double height, double rib, double ribHeight);

/// Writes the model's shape as an OCCT BREP file (samples are made this way).
void writeBrep(const Model& model, const std::string& path);

/// Writes the model's shape as a STEP file (AP214), with names where the model has them.
void writeStep(const Model& model, const std::string& path);

}  // namespace galm::model
