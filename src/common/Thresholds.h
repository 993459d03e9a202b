#pragma once
/// \file Thresholds.h
/// The dihedral-angle thresholds galm's stages share, one per concept, each defined once
/// here; option structs take their defaults from these, and the command line from the
/// option structs. Angles are in degrees.

namespace galm {

/// Largest dihedral angle of a boundary-layer tet: the thesis reads "close to pi" in the
/// prism validity test (6.2.3) as pi - pi/30, a 6-degree margin from a flat tet.
inline constexpr double kLayerMaxDihedralDeg = 174.0;

/// Largest dihedral angle the volume repair aims to leave in the fill and in refined thin
/// sections: a tet over it is smoothed or reconnected, and the check stage counts it.
inline constexpr double kFillMaxDihedralDeg = 170.0;

/// A tet with a dihedral angle at or above this is flat: numerically a sliver of no volume
/// for a solver; the check stage counts them and the repairs never make one.
inline constexpr double kFlatDihedralDeg = 175.0;

/// A tet with a dihedral angle above this is a sliver for the sliver removal (Appendix A's
/// swaps), and a thin-path split (ch. 12) may not make one.
inline constexpr double kSliverDihedralDeg = 165.0;

/// A surface triangle with a corner angle above this is flat: every tet on it has a
/// dihedral angle near it (at the edge from that corner to its fourth vertex), so the
/// flat-triangle repair removes such triangles before the fill, and no later change to a
/// model face's triangulation may make one.
inline constexpr double kFlatTriangleAngleDeg = 165.0;

/// Quality swaps (13.2) work around tets whose largest dihedral angle exceeds this.
inline constexpr double kSwapDihedralDeg = 150.0;

/// Two points closer than this fraction of the model's bounding-box diagonal are the same
/// point up to round-off (a relative bound: a model in metres and in millimetres alike).
inline constexpr double kRoundOffRelative = 1e-12;

}  // namespace galm
