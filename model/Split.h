#pragma once
/// \file Split.h
/// A model cut into more regions by faces laid inside its regions, and the map from the
/// cut model's entities back to the model's. The thin-section method rebuilds bodies that
/// are thin everywhere; a region where a thin wall meets thick parts (a web between
/// flanges, the wall of a casting between its bosses) is cut where the wall's two sides
/// end at the thick part, so that the wall is a body of its own, rebuilt, while the thick
/// part keeps an isotropic mesh stitched to it. The mesh made on the cut model is then
/// classified back on the model (the cut faces' triangles are interior).

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "model/Model.h"

namespace galm::model {

/// The cut model and where each of its entities lies in the original model.
struct SplitModel {
  Model model;  ///< the cut model
  /// [dim][tag in the cut model] -> the original entity it lies in: a piece of a face ->
  /// the face; a cut face -> its region; a new edge on a face -> the face; and so on.
  std::array<std::vector<EntityId>, 4> origin;
  int cutFaces = 0;  ///< faces added by the cut
  std::vector<std::string> skipped;  ///< cuts whose ruled face could not be made, with why
};

/// One cut: the ruled face between a model edge and the curve facing it across a region,
/// joined by straight segments between matching points (directions matched by the ends).
struct RuledCut {
  int edge = -1;          ///< the model edge on one side
  int oppositeEdge = -1;  ///< the model edge facing it, or -1:
  /// the points of a curve on the opposite face (the edge's image, where that face runs on
  /// past the wall's end), from the image of the edge's start to that of its end.
  std::vector<Vec3> oppositePoints;
};

/// Cuts `model` by the ruled faces of `cuts`; a cut whose ruled face cannot be made is
/// skipped (and listed). Throws Error(Meshing) if the cut adds no region.
SplitModel splitByRuledFaces(const Model& model, const std::vector<RuledCut>& cuts);

}  // namespace galm::model
