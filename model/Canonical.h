#pragma once
/// \file Canonical.h
/// The canonical copy of a model that Gmsh meshes (common/Normalise.h): the model scaled to
/// the canonical size, every real of its geometry rounded, so that the same part drawn in
/// other units (or scaled by OCCT with round-off) gives the same copy, bit for bit.

#include <string>

#include "model/Model.h"

namespace galm::model {

/// A canonical copy, and why its reals could not be rounded if they could not.
struct CanonicalCopy {
  Model model;            ///< scaledModel(model, factor), rounded when `unrounded` is empty
  std::string unrounded;  ///< empty, or why the copy is scaled only (then meshes of the part
                          ///< in other units are alike, not equal: common/Normalise.h)
};

/// `model` scaled by `factor` (scaledModel: same numbering, names, scaled tolerances), with
/// every real of its geometry (points, curve and surface coefficients, parameters,
/// tolerances) rounded by canonicalReal. Throws Error(Input) for a bad factor.
CanonicalCopy canonicalModel(const Model& model, double factor);

}  // namespace galm::model
