#pragma once
/// \file FillSizing.h
/// Surface sizes the volume fill needs beside the layers. Where a layered wall faces
/// another model face across a gap, the layers (as the proximity rule will leave them)
/// leave the fill a slab between their tops and that face. TetGen keeps the boundary
/// triangulation, so a slab much thinner than the surface triangles on either side can
/// only be filled with flat tets (dihedral angles near 180 degrees): a thin block of a
/// block-decomposed domain around a leading edge, a narrow slot beside a wall. Such places
/// are found on the first surface mesh, before any layer is grown, and the surface is
/// meshed again with sizes that put at most `maxSlabAspect` triangle lengths across the
/// slab's thickness, graded back to the user's sizes away from it.
///
/// The rule is the proximity rule's (LayerProximity.h) seen from the fill: the gap along
/// each wall vertex's normal, the layers' share of it, the slab that is left.

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "common/Vec.h"
#include "layers/LayerProximity.h"
#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::layers {

/// Options of the fill's refinement beside the layers.
struct FillSizingOptions {
  /// Largest ratio of the surface mesh size to the thickness of the slab the layers leave
  /// the fill (8: a fold of at most about 175 degrees where a slab vertex lies over the
  /// middle of a triangle; the multiblock aircraft's thin blocks show folds past 175 at
  /// 20 and none at 11). 0: off.
  double maxSlabAspect = 8.0;
  /// Growth of the refined size with the distance from where it is asked (a size field
  /// s + grading * distance, so the refinement reaches the face across the slab and
  /// fades out over a few triangles).
  double grading = 0.3;
  /// The refined size is never below the local surface mesh size divided by this.
  double maxRefinement = 8.0;
  /// A vertex asks for refinement only if its size falls by more than this factor.
  double minGain = 1.5;
  /// The field asks nothing where it is coarser than this many times the largest local
  /// mesh size of the vertices that asked (the graded sizes there are coarser than the
  /// walls' own mesh).
  double reachFactor = 4.0;
};

/// The sizes asked for: a field min_i (size_i + grading * |x - point_i|) over the points
/// where the slab is too thin, cut off where it exceeds a ceiling (there it asks nothing).
class FillSizes {
 public:
  /// The field of `sizes` at `points` with `grading` (both vectors of the same length),
  /// asking nothing where it is over `ceiling`: a query looks only at the points within
  /// (ceiling - smallest) / grading, so its cost stays bounded however many points ask.
  FillSizes(std::vector<Vec3> points, std::vector<double> sizes, double grading,
            double ceiling = std::numeric_limits<double>::infinity());
  ~FillSizes();
  FillSizes(FillSizes&&) noexcept;
  FillSizes& operator=(FillSizes&&) noexcept;

  /// The size asked for at p (+infinity where nothing is asked).
  double at(const Vec3& p) const;
  /// The number of wall vertices that asked for refinement.
  int count() const { return int(sizes_.size()); }
  /// The smallest size asked for (+infinity if none).
  double smallest() const;

 private:
  struct Index;
  std::vector<Vec3> points_;
  std::vector<double> sizes_;
  double grading_ = 0;
  double ceiling_ = 0;
  double smallest_ = 0;
  std::unique_ptr<Index> index_;
};

/// The layers asked for at a vertex: their total height, and for a thin wall's stack its
/// share of the gap (attrib::LayerStack::gapShare; 0: a boundary-layer stack).
struct LayerHeight {
  LayerHeight(double total, double gapShare = 0) : total(total), gapShare(gapShare) {}
  double total;     ///< total height asked
  double gapShare;  ///< share of the gap a thin wall's stack fills
};

/// The layers asked for at a vertex on the layered use `use` (nullopt: the use has none).
using LayerTotalAt = std::function<std::optional<LayerHeight>(FaceUse use, const Vec3& x)>;

/// Finds the wall vertices of `surface` (a classified surface mesh) whose layers would
/// leave the fill a slab thinner than the local mesh size / maxSlabAspect, with the
/// proximity rule `proximity` applied to the heights from `totalAt`.
FillSizes fillSizes(const mesh::Mesh& surface, const model::Model& model,
                    const LayerTotalAt& totalAt, const ProximityOptions& proximity,
                    const FillSizingOptions& options = {});

}  // namespace galm::layers
