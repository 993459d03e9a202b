#pragma once
/// \file MeshSlice.h
/// A slice through a mesh drawn as SVG: the polygons where a plane cuts the cells near a
/// point, coloured by layer index (the fill's cells grey), so that an analyst sees the
/// layers of a report without opening a viewer.

#include <string>
#include <vector>

#include "common/Vec.h"
#include "mesh/Mesh.h"

namespace galm::io {

/// Where to cut and how much to show.
struct SliceSpec {
  Vec3 point = Vec3::Zero();        ///< the centre of the picture, on the plane
  Vec3 normal = Vec3::UnitZ();      ///< the plane's normal
  double halfWidth = 1;             ///< the picture shows a square of twice this side
  std::string title;                ///< its caption
};

/// The plane through `point` that holds the normal of the boundary triangle nearest it (the
/// wall's normal: the layers show as bands), with a picture `widthInTriangles` times that
/// triangle's size wide.
SliceSpec sliceAcrossWall(const mesh::Mesh& m, const Vec3& point, double widthInTriangles, std::string title);

/// The slice as an <svg> element (width `pixels`): one <polygon> per cut cell, with the
/// layer index in its class (`layer-K`, or `fill`), and a legend.
std::string sliceSvg(const mesh::Mesh& m, const std::vector<int>& layerOfTet, const std::vector<int>& layerOfPrism,
                     const SliceSpec& spec, int pixels = 480);

}  // namespace galm::io
