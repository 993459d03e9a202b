#pragma once
/// \file Scaled.h
/// A model at another scale: the canonical copy that Gmsh meshes (common/Normalise.h,
/// surface/SurfaceMesher.cpp), unit conversion, and the scale-invariance tests, which mesh a
/// part scaled by powers of two (exact in floating point) and compare.

#include "model/Model.h"

namespace galm::model {

/// `model` scaled by `factor` (> 0) about the origin, with its names, entity numbering and
/// stored tolerances scaled alike (exactly, below OCCT's Precision::Confusion() too); throws
/// Error(Input) for a factor that is not positive and finite.
Model scaledModel(const Model& model, double factor);

/// The parameters on entity `e` (an edge or a face) of the unscaled model of the point whose
/// parameters on the same entity of `scaled` = scaledModel(model, factor) are `param`: OCCT
/// parametrises some curves and surfaces by length (lines, planes, a cylinder's axis), which
/// scale with the model. For an edge the parameter is param.x(); y stays 0.
Vec2 unscaledParam(const Model& scaled, EntityId e, const Vec2& param, double factor);

}  // namespace galm::model
