#pragma once
/// \file StarKernel.h
/// The kernel of a star-shaped cavity: the points from which every face of its boundary is
/// seen from inside. A new vertex there makes every cell of the cavity's star positive
/// (HybridCells' split prisms and shell pyramids); each cell's orientation is linear in the
/// vertex, so the kernel is an intersection of half-spaces and its deepest point (the
/// Chebyshev centre) the solution of a small linear program (CGAL's exact LP solver).

#include <optional>
#include <vector>

#include "common/Vec.h"

namespace galm::layers {

/// The open half-space of the points x with normal · (x - point) > 0.
struct HalfSpace {
  Vec3 normal;  ///< toward the inside (any length but 0)
  Vec3 point;   ///< a point on its plane
};

/// The point deepest inside all of `halfSpaces` (largest distance to the nearest plane), if
/// their intersection has an interior point within `reach` of `near` (which bounds the
/// program where the half-spaces leave it open).
std::optional<Vec3> kernelCentre(const std::vector<HalfSpace>& halfSpaces, const Vec3& near, double reach);

}  // namespace galm::layers
