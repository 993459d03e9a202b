#include "io/QualityReport.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "common/Predicates.h"
#include "mesh/Quality.h"
#include "mesh/Topology.h"

namespace galm::io {

namespace {

using mesh::Entity;
using mesh::Topo;

// Corner tets of a prism, one per vertex: the vertex, its two neighbours in its own
// triangle and its neighbour across the layer, ordered so that every corner tet of a
// positive prism is positive (Topology.h: (0,1,2) has its normal toward (3,4,5)).
constexpr int kPrismCorners[6][4] = {{0, 1, 2, 3}, {1, 2, 0, 4}, {2, 0, 1, 5},
                                     {3, 5, 4, 0}, {4, 3, 5, 1}, {5, 4, 3, 2}};
// Corner tets of a pyramid at its four base vertices (the apex has four neighbours, so it
// has no single corner tet; the base corners already see every face).
constexpr int kPyramidCorners[4][4] = {{0, 1, 3, 4}, {1, 2, 0, 4}, {2, 3, 1, 4}, {3, 0, 2, 4}};

// True if any corner tet of the element is non-positive by the exact predicate.
template <size_t N>
bool anyCornerInverted(const mesh::Mesh& m, Entity e, const int (&corners)[N][4]) {
  const mesh::EntityList v = m.vertices(e);
  for (const auto& c : corners) {
    if (orient3d(m.point(v[c[0]]), m.point(v[c[1]]), m.point(v[c[2]]), m.point(v[c[3]])) <= 0)
      return true;
  }
  return false;
}

// Calls f(entity) for every live entity of topology t, in index order.
template <class F>
void forLive(const mesh::Mesh& m, Topo t, F&& f) {
  const int n = m.capacity(t);
  for (int32_t i = 0; i < n; ++i) {
    const Entity e{t, i};
    if (m.alive(e)) f(e);
  }
}

// JSON has no infinity or NaN; nlohmann would silently write null, so say so explicitly.
nlohmann::ordered_json number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

std::string fmt(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

}  // namespace

QualityReport computeQualityReport(const mesh::Mesh& m, const QualityOptions& options) {
  QualityReport r;

  // Every topology is listed, zeros included, so scripts see a fixed set of keys.
  for (int t = 0; t < mesh::kTopoCount; ++t) r.counts[mesh::nameOf(Topo(t))] = m.count(Topo(t));

  double minDihedral = std::numeric_limits<double>::infinity();
  double maxDihedral = -std::numeric_limits<double>::infinity();
  double minAspect = std::numeric_limits<double>::infinity();
  double maxAspect = -std::numeric_limits<double>::infinity();
  double sumAspect = 0;
  double minQuality = std::numeric_limits<double>::infinity();
  int tets = 0;

  forLive(m, Topo::Tet, [&](Entity e) {
    const mesh::EntityList v = m.vertices(e);
    const Vec3& a = m.point(v[0]);
    const Vec3& b = m.point(v[1]);
    const Vec3& c = m.point(v[2]);
    const Vec3& d = m.point(v[3]);
    ++tets;

    // Validity is decided by the exact predicate; the floating-point quality only grades
    // the tets that are valid.
    const double quality = mesh::tetQuality(a, b, c, d);
    if (orient3d(a, b, c, d) <= 0)
      ++r.inverted;
    else if (quality < options.degenerateQuality)
      ++r.degenerate;
    minQuality = std::min(minQuality, quality);

    double angles[6];
    mesh::tetDihedralAngles(a, b, c, d, angles);
    for (double deg : angles) {
      if (!std::isfinite(deg)) continue;  // a flat tet may have undefined angles
      minDihedral = std::min(minDihedral, deg);
      maxDihedral = std::max(maxDihedral, deg);
      // 10-degree bins; 180 (and rounding noise past it) belongs to the last bin.
      const int bin = std::clamp(int(std::floor(deg / 10.0)), 0, 17);
      ++r.dihedralHistogram[bin];
    }

    const double aspect = mesh::tetAspectRatio(a, b, c, d);
    minAspect = std::min(minAspect, aspect);
    maxAspect = std::max(maxAspect, aspect);
    sumAspect += aspect;

    const EntityId on = m.classification(e);
    if (on.dim == 3) {
      r.regionVolume[on.tag] += tetVolume(a, b, c, d);
      ++r.regionTets[on.tag];
    }
  });

  // Prisms and pyramids (boundary layers) are only checked for inversion; their shape
  // measures are not defined in Quality.h.
  // Their volumes (by one decomposition into tets) count in their regions' volumes.
  auto addVolume = [&](Entity e, std::initializer_list<std::array<int, 4>> tets) {
    const EntityId on = m.classification(e);
    if (on.dim != 3) return;
    const mesh::EntityList v = m.vertices(e);
    for (const std::array<int, 4>& t : tets)
      r.regionVolume[on.tag] += tetVolume(m.point(v[t[0]]), m.point(v[t[1]]), m.point(v[t[2]]), m.point(v[t[3]]));
  };
  forLive(m, Topo::Prism, [&](Entity e) {
    if (anyCornerInverted(m, e, kPrismCorners)) ++r.inverted;
    addVolume(e, {{0, 1, 2, 5}, {0, 1, 5, 4}, {0, 4, 5, 3}});
  });
  forLive(m, Topo::Pyramid, [&](Entity e) {
    if (anyCornerInverted(m, e, kPyramidCorners)) ++r.inverted;
    addVolume(e, {{0, 1, 2, 4}, {0, 2, 3, 4}});
  });

  if (tets > 0) {
    r.minQuality = minQuality;
    r.minAspectRatio = minAspect;
    r.maxAspectRatio = maxAspect;
    r.meanAspectRatio = sumAspect / tets;
    if (minDihedral <= maxDihedral) {  // at least one finite angle
      r.minDihedralDeg = minDihedral;
      r.maxDihedralDeg = maxDihedral;
    }
  }

  // A triangle on the boundary of the meshed volume (fewer than two elements) must lie on
  // a model face; one that does not is a hole or a crack in the classification.
  const bool hasRegions = m.countDim(3) > 0;
  forLive(m, Topo::Triangle, [&](Entity e) {
    const EntityId on = m.classification(e);
    if (on.dim == 2)
      ++r.faceTriangles[on.tag];
    else if (hasRegions && m.up(e).size() < 2)
      ++r.unclassifiedBoundaryTriangles;
  });
  return r;
}

std::string toJson(const QualityReport& r) {
  // ordered_json keeps the insertion order below, so the file reads in the same order as
  // the text report and diffs of golden statistics stay stable.
  nlohmann::ordered_json j;
  nlohmann::ordered_json counts = nlohmann::ordered_json::object();
  for (const auto& [name, n] : r.counts) counts[name] = n;
  j["counts"] = counts;
  j["inverted"] = r.inverted;
  j["degenerate"] = r.degenerate;
  nlohmann::ordered_json hist = nlohmann::ordered_json::array();
  for (int n : r.dihedralHistogram) hist.push_back(n);
  j["dihedral"] = {{"min", number(r.minDihedralDeg)},
                   {"max", number(r.maxDihedralDeg)},
                   {"histogram", hist}};
  j["aspect_ratio"] = {{"min", number(r.minAspectRatio)},
                       {"mean", number(r.meanAspectRatio)},
                       {"max", number(r.maxAspectRatio)}};
  j["min_quality"] = number(r.minQuality);
  nlohmann::ordered_json regions = nlohmann::ordered_json::array();
  for (const auto& [tag, tets] : r.regionTets) {
    const auto vol = r.regionVolume.find(tag);
    const double v = vol == r.regionVolume.end() ? 0.0 : vol->second;
    nlohmann::ordered_json entry = {{"region", tag}, {"tets", tets}, {"volume", number(v)}};
    if (auto cad = r.regionCadVolume.find(tag); cad != r.regionCadVolume.end()) {
      entry["cad_volume"] = number(cad->second);
      entry["volume_deviation"] = number(cad->second != 0 ? (v - cad->second) / cad->second : 0.0);
    }
    regions.push_back(entry);
  }
  j["regions"] = regions;
  nlohmann::ordered_json faces = nlohmann::ordered_json::array();
  for (const auto& [tag, n] : r.faceTriangles) faces.push_back({{"face", tag}, {"triangles", n}});
  j["faces"] = faces;
  j["unclassified_boundary_triangles"] = r.unclassifiedBoundaryTriangles;
  return j.dump(2) + "\n";
}

std::string toText(const QualityReport& r) {
  std::ostringstream out;
  char line[256];
  auto row = [&](const char* label, const std::string& value) {
    std::snprintf(line, sizeof line, "%-34s %s\n", label, value.c_str());
    out << line;
  };

  out << "elements\n";
  for (const auto& [name, n] : r.counts) {
    std::snprintf(line, sizeof line, "  %-32s %d\n", name.c_str(), n);
    out << line;
  }
  row("inverted elements", std::to_string(r.inverted));
  row("degenerate elements", std::to_string(r.degenerate));
  row("dihedral angle (deg)", "min " + fmt(r.minDihedralDeg) + "  max " + fmt(r.maxDihedralDeg));
  row("aspect ratio", "min " + fmt(r.minAspectRatio) + "  mean " + fmt(r.meanAspectRatio) +
                          "  max " + fmt(r.maxAspectRatio));
  row("min quality (mean ratio)", fmt(r.minQuality));
  row("unclassified boundary triangles", std::to_string(r.unclassifiedBoundaryTriangles));

  out << "regions\n";
  for (const auto& [tag, tets] : r.regionTets) {
    const auto vol = r.regionVolume.find(tag);
    const double v = vol == r.regionVolume.end() ? 0.0 : vol->second;
    std::string cadText;
    if (auto cad = r.regionCadVolume.find(tag); cad != r.regionCadVolume.end() && cad->second != 0)
      cadText = " (CAD " + fmt(cad->second) + ", " + fmt(100.0 * (v - cad->second) / cad->second) + "%)";
    std::snprintf(line, sizeof line, "  R%-31d %d tets, volume %s%s\n", tag, tets,
                  fmt(v).c_str(), cadText.c_str());
    out << line;
  }
  out << "faces\n";
  for (const auto& [tag, n] : r.faceTriangles) {
    std::snprintf(line, sizeof line, "  F%-31d %d triangles\n", tag, n);
    out << line;
  }

  // Bars are scaled to the fullest bin so that the shape of the distribution is visible
  // whatever the mesh size; a non-empty bin always gets at least one '#'.
  out << "dihedral angle histogram\n";
  constexpr int kWidth = 50;
  const int most = *std::max_element(r.dihedralHistogram.begin(), r.dihedralHistogram.end());
  for (int i = 0; i < 18; ++i) {
    const int n = r.dihedralHistogram[i];
    int bar = most > 0 ? int(std::llround(double(n) * kWidth / most)) : 0;
    if (n > 0 && bar == 0) bar = 1;
    std::snprintf(line, sizeof line, "  %3d-%3d %10d |%s\n", i * 10, i * 10 + 10, n,
                  std::string(bar, '#').c_str());
    out << line;
  }
  return out.str();
}

}  // namespace galm::io
