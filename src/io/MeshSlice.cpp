#include "io/MeshSlice.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "mesh/Topology.h"

namespace galm::io {

using mesh::Entity;
using mesh::Topo;

namespace {

// Fill colours of the layers, cycling (a colour-blind-safe qualitative palette).
constexpr const char* kLayerColours[] = {"#0072b2", "#e69f00", "#009e73", "#cc79a7", "#56b4e9",
                                         "#d55e00", "#f0e442", "#332288", "#88ccee", "#117733"};
constexpr int kColours = int(sizeof kLayerColours / sizeof kLayerColours[0]);
// How far off its point a slice's plane is also tried, as a share of the picture's half width.
constexpr double kSliceOffset = 0.05;

// Two unit vectors spanning the plane with normal n.
void basisOf(const Vec3& n, Vec3& u, Vec3& v) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  u = n.cross(a).normalized();
  v = n.cross(u).normalized();
}

}  // namespace

SliceSpec sliceAcrossWall(const mesh::Mesh& m, const Vec3& point, double widthInTriangles, std::string title) {
  SliceSpec s;
  s.point = point;
  s.title = std::move(title);
  double best = std::numeric_limits<double>::infinity();
  Vec3 wall = Vec3::UnitZ();
  double size = 0;
  for (Entity f : m.entities(2)) {
    if (m.classification(f).dim != 2) continue;
    const mesh::EntityList v = m.vertices(f);
    if (v.size() != 3) continue;
    const Vec3 c = (m.point(v[0]) + m.point(v[1]) + m.point(v[2])) / 3.0;
    const double d = (c - point).squaredNorm();
    if (d >= best) continue;
    best = d;
    wall = (m.point(v[1]) - m.point(v[0])).cross(m.point(v[2]) - m.point(v[0]));
    size = std::max({(m.point(v[1]) - m.point(v[0])).norm(), (m.point(v[2]) - m.point(v[1])).norm(),
                     (m.point(v[0]) - m.point(v[2])).norm()});
  }
  if (wall.norm() > 0) wall.normalize();
  // The plane holds the wall's normal: its normal is the wall normal crossed with the axis
  // least along it.
  const Vec3 axis = std::abs(wall.x()) <= std::abs(wall.y()) && std::abs(wall.x()) <= std::abs(wall.z()) ? Vec3::UnitX()
                    : std::abs(wall.y()) <= std::abs(wall.z())                                         ? Vec3::UnitY()
                                                                                                     : Vec3::UnitZ();
  s.normal = wall.cross(axis).normalized();
  s.halfWidth = std::max(size, 1e-300) * widthInTriangles / 2;
  return s;
}

namespace {

struct CutCell {
  std::vector<std::pair<double, double>> points;  // in the plane's (u, v) coordinates
  int layer = -1;
};

// The sections of the cells near spec.point by the plane through `origin` (spec's normal).
std::vector<CutCell> cut(const mesh::Mesh& m, const std::vector<int>& layerOfTet, const std::vector<int>& layerOfPrism,
                         const SliceSpec& spec, const Vec3& origin, const Vec3& n, const Vec3& u, const Vec3& v) {
  const double w = spec.halfWidth;
  std::vector<CutCell> out;
  for (Entity c : m.entities(3)) {
    const mesh::EntityList cv = m.vertices(c);
    // Cheap rejections: the cell must straddle the plane and come within the window.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    bool near = false;
    for (Entity x : cv) {
      const Vec3 d = m.point(x) - origin;
      const double h = d.dot(n);
      lo = std::min(lo, h), hi = std::max(hi, h);
      near = near || (std::abs(d.dot(u)) < 1.5 * w && std::abs(d.dot(v)) < 1.5 * w);
    }
    if (!(lo < 0 && hi > 0) || !near) continue;
    // Where the plane crosses the cell's edges, ordered about their centre (a section of a
    // convex cell is convex).
    CutCell cc;
    const int edges = mesh::edgeCountOf(c.topo);
    for (int e = 0; e < edges; ++e) {
      const std::span<const int8_t> ends = mesh::edgeVerticesOf(c.topo, e);
      const Vec3 a = m.point(cv[ends[0]]), b = m.point(cv[ends[1]]);
      const double ha = (a - origin).dot(n), hb = (b - origin).dot(n);
      if ((ha < 0) == (hb < 0)) continue;
      const Vec3 x = a + (ha / (ha - hb)) * (b - a) - spec.point;
      cc.points.emplace_back(x.dot(u), x.dot(v));
    }
    if (cc.points.size() < 3) continue;
    double cx = 0, cy = 0;
    for (const auto& [x, y] : cc.points) cx += x, cy += y;
    cx /= double(cc.points.size()), cy /= double(cc.points.size());
    std::sort(cc.points.begin(), cc.points.end(), [&](const auto& p, const auto& q) {
      return std::atan2(p.second - cy, p.first - cx) < std::atan2(q.second - cy, q.first - cx);
    });
    const std::vector<int>& of = c.topo == Topo::Prism ? layerOfPrism : layerOfTet;
    cc.layer = c.topo == Topo::Pyramid ? -1 : size_t(c.index) < of.size() ? of[size_t(c.index)] : -1;
    out.push_back(std::move(cc));
  }
  return out;
}

}  // namespace

std::string sliceSvg(const mesh::Mesh& m, const std::vector<int>& layerOfTet, const std::vector<int>& layerOfPrism,
                     const SliceSpec& spec, int pixels) {
  Vec3 u, v;
  const Vec3 n = spec.normal.normalized();
  basisOf(n, u, v);
  const double w = spec.halfWidth, scale = pixels / (2 * w);
  // A point on a model edge may put the plane on a model face (nothing straddles it): the
  // plane is also tried a little off the point, on either side, and the fullest cut kept.
  std::vector<CutCell> cells;
  for (double offset : {0.0, kSliceOffset, -kSliceOffset}) {
    std::vector<CutCell> c = cut(m, layerOfTet, layerOfPrism, spec, spec.point + offset * w * n, n, u, v);
    if (c.size() > cells.size()) cells = std::move(c);
  }
  std::ostringstream svg;
  svg << "<svg class=\"slice\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << pixels << "\" height=\"" << pixels
      << "\" viewBox=\"0 0 " << pixels << " " << pixels << "\">\n<title>" << spec.title << "</title>\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  int maxLayer = -1;
  for (const CutCell& cc : cells) {
    maxLayer = std::max(maxLayer, cc.layer);
    svg << "<polygon class=\"" << (cc.layer >= 0 ? "layer-" + std::to_string(cc.layer) : std::string("fill"))
        << "\" fill=\"" << (cc.layer >= 0 ? kLayerColours[cc.layer % kColours] : "#d9d9d9")
        << "\" stroke=\"#333\" stroke-width=\"0.4\" points=\"";
    for (const auto& [x, y] : cc.points) {
      char b[64];
      std::snprintf(b, sizeof b, "%.2f,%.2f ", (x + w) * scale, (w - y) * scale);
      svg << b;
    }
    svg << "\"/>\n";
  }
  // Legend: one swatch per layer index seen, and the fill.
  for (int l = -1; l <= maxLayer && l < 12; ++l) {
    const int y = 8 + 16 * (l + 1);
    svg << "<rect x=\"8\" y=\"" << y << "\" width=\"12\" height=\"12\" fill=\"" << (l >= 0 ? kLayerColours[l % kColours] : "#d9d9d9")
        << "\" stroke=\"#333\"/><text x=\"24\" y=\"" << y + 10 << "\" font-size=\"11\">"
        << (l >= 0 ? "layer " + std::to_string(l + 1) : std::string("fill")) << "</text>\n";
  }
  char bar[200];
  std::snprintf(bar, sizeof bar, "<text x=\"8\" y=\"%d\" font-size=\"11\">%s; %zu cells cut; picture %.4g wide</text>\n",
                pixels - 8, spec.title.c_str(), cells.size(), 2 * w);
  svg << bar << "</svg>\n";
  return svg.str();
}

}  // namespace galm::io
