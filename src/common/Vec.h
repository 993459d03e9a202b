#pragma once
/// \file Vec.h
/// Small fixed-size vectors used across galm (Eigen).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace galm {
using Vec3 = Eigen::Vector3d;  ///< a point or direction in model space
using Vec2 = Eigen::Vector2d;  ///< a parametric coordinate (u, v); edges use only u
}  // namespace galm
