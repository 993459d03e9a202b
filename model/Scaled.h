#pragma once
/// \file Scaled.h
/// A model at another scale: unit conversion, and the scale-invariance tests, which mesh a
/// part scaled by powers of two (exact in floating point) and compare.

#include "model/Model.h"

namespace galm::model {

/// `model` scaled by `factor` (> 0) about the origin, with its names, entity numbering and
/// tolerances scaled alike; throws Error(Input) for a factor that is not positive and finite.
Model scaledModel(const Model& model, double factor);

}  // namespace galm::model
