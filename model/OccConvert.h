#pragma once
/// \file OccConvert.h
/// The one place where OCCT's gp types meet Eigen (Netgen's occ_utils habit): conversions
/// of points, vectors and parameter pairs in both directions. Private to the model folder.

#include <gp_Pnt.hxx>
#include <gp_Pnt2d.hxx>
#include <gp_Vec.hxx>
#include <gp_Vec2d.hxx>
#include <gp_XYZ.hxx>

#include "common/Vec.h"

namespace galm::model::occ {

/// OCCT point -> Eigen.
inline Vec3 toVec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
/// OCCT vector -> Eigen.
inline Vec3 toVec(const gp_Vec& v) { return {v.X(), v.Y(), v.Z()}; }
/// OCCT coordinate triple -> Eigen.
inline Vec3 toVec(const gp_XYZ& v) { return {v.X(), v.Y(), v.Z()}; }
/// OCCT 2D point -> Eigen.
inline Vec2 toVec(const gp_Pnt2d& p) { return {p.X(), p.Y()}; }
/// OCCT 2D vector -> Eigen.
inline Vec2 toVec(const gp_Vec2d& v) { return {v.X(), v.Y()}; }
/// Eigen -> OCCT point.
inline gp_Pnt toPnt(const Vec3& p) { return gp_Pnt(p.x(), p.y(), p.z()); }
/// Eigen -> OCCT vector.
inline gp_Vec toGpVec(const Vec3& v) { return gp_Vec(v.x(), v.y(), v.z()); }
/// Eigen -> OCCT 2D point.
inline gp_Pnt2d toPnt2d(const Vec2& p) { return gp_Pnt2d(p.x(), p.y()); }

}  // namespace galm::model::occ
