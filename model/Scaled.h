#pragma once
/// \file Scaled.h
/// A model's shape scaled about the origin. Gmsh's tolerances are absolute, so the same
/// part in metres and in millimetres got different surface meshes; the surface stage hands
/// Gmsh a copy scaled to a bounding-box diagonal near 1 (ScaledShape) and maps the nodes it
/// gets back to the model's coordinates and parameters. scaledModel makes a whole model at
/// another scale (unit conversion, and the scale-invariance tests).

#include <memory>

#include "common/Vec.h"
#include "model/Model.h"

namespace galm::model {

/// The power of two that scales `model`'s bounding-box diagonal into [0.5, 1).
double normalisingFactor(const Model& model);

/// A copy of a model's shape scaled by a factor about the origin, with the maps from the
/// copy's parameters to the model's. Its entities are the model's, one to one and in the
/// same TopExp order. Not copyable; it must outlive any Gmsh session that imported it.
class ScaledShape {
 public:
  /// Scales `model`'s shape by `factor` (> 0); factor 1 refers to the model's own shape.
  ScaledShape(const Model& model, double factor);
  ~ScaledShape();
  ScaledShape(const ScaledShape&) = delete;
  ScaledShape& operator=(const ScaledShape&) = delete;

  /// The scale factor: a point p of the model is factor * p in the copy.
  double factor() const { return factor_; }
  /// The copy as an opaque `const TopoDS_Shape*`, for Gmsh's importShapesNativePointer.
  const void* nativeShape() const;
  /// The model's (u, v) on `face` of the copy's (u, v) there (planes, cylinders, cones and
  /// extrusions are parametrised by length, so their parameters scale too).
  Vec2 modelFaceParam(int face, const Vec2& copyUv) const;
  /// The model's parameter on `edge` of the copy's (lines' parameters are lengths).
  double modelEdgeParam(int edge, double copyT) const;

 private:
  struct Impl;
  double factor_;
  std::unique_ptr<Impl> impl_;
};

/// `model` scaled by `factor` (> 0) about the origin, with its names, entity numbering and
/// tolerances scaled alike; throws Error(Input) for a factor that is not positive and finite.
Model scaledModel(const Model& model, double factor);

}  // namespace galm::model
