#pragma once
/// \file CanonicalFrame.h
/// The mesh moved into the canonical frame (common/Normalise.h) while the fill is repaired.
/// TetGen fills the cavity's canonical copy, so the part in other units gets the same tets;
/// but its points scaled back carry round-off of the factor, and the repair's discrete
/// choices (which sliver to reconnect first, whether a move improves the worst angle) flip
/// on round-off where two candidates tie. In the canonical frame the repair sees the same
/// points, bit for bit, whatever the part's units.

#include <map>
#include <memory>
#include <tuple>
#include <vector>

#include "mesh/Mesh.h"
#include "volume/FlatTriangles.h"

namespace galm::volume {

/// Every vertex of a mesh at canonicalCoordinate(factor * x) while the frame lives, and
/// back at its own point (if the repair left it) or at the repair's point scaled back.
class CanonicalFrame {
 public:
  /// Moves every vertex of `m` into the frame of `factor` (normalisingFactor of the cavity).
  CanonicalFrame(mesh::Mesh& m, double factor);
  CanonicalFrame(const CanonicalFrame&) = delete;
  CanonicalFrame& operator=(const CanonicalFrame&) = delete;
  /// Moves the vertices back (restore(), if not called yet).
  ~CanonicalFrame();

  /// `closest` (in the model's units) as seen from the frame: the point it returns is
  /// rounded into the frame, and a vertex the repair puts there goes back to the exact one.
  ClosestPointFn inFrame(ClosestPointFn closest) const;

  /// Moves every vertex back: one the repair did not move to its own point, exactly.
  void restore();

 private:
  using Key = std::tuple<double, double, double>;
  mesh::Mesh& m_;
  double factor_;
  int vertices_;                 // the vertex capacity before the repair
  std::vector<Vec3> own_;        // by vertex index: the point before
  std::vector<Vec3> canonical_;  // by vertex index: the point in the frame
  // Projections onto the model made in the frame: their rounded point, and the exact one.
  std::shared_ptr<std::map<Key, Vec3>> projected_ = std::make_shared<std::map<Key, Vec3>>();
  bool restored_ = false;
};

}  // namespace galm::volume
