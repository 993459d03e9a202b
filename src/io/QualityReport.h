#pragma once
/// \file QualityReport.h
/// Mesh statistics for `galm check` and for the report `galm mesh` writes: element counts,
/// inverted and degenerate elements, dihedral angles with a histogram, aspect ratios and
/// the volume of each region.

#include <array>
#include <map>
#include <string>

#include "mesh/Mesh.h"

namespace galm::io {

/// Options of the report.
struct QualityOptions {
  /// A tet whose mean-ratio quality is below this (but positive volume) counts as degenerate.
  double degenerateQuality = 1e-6;
};

/// Statistics of a mesh.
struct QualityReport {
  std::map<std::string, int> counts;  ///< live entities per topology name ("tet", ...)
  int inverted = 0;                   ///< elements with non-positive volume (exact test)
  int degenerate = 0;                 ///< valid elements with quality below the threshold
  double minDihedralDeg = 0;          ///< smallest tet dihedral angle (degrees)
  double maxDihedralDeg = 0;          ///< largest tet dihedral angle (degrees)
  std::array<int, 18> dihedralHistogram{};  ///< dihedral angles per 10-degree bin [0,180)
  double minAspectRatio = 0;          ///< smallest tet aspect ratio (1 = regular)
  double meanAspectRatio = 0;         ///< mean tet aspect ratio
  double maxAspectRatio = 0;          ///< largest tet aspect ratio
  double minQuality = 0;              ///< smallest mean-ratio quality
  std::map<int, double> regionVolume;  ///< summed tet volume per model region tag
  std::map<int, int> regionTets;       ///< tets per model region tag
  /// CAD volume per model region tag, where the caller knows the model (galm mesh fills
  /// it); reported beside the mesh volume with the relative deviation.
  std::map<int, double> regionCadVolume;
  std::map<int, int> faceTriangles;    ///< boundary triangles per model face tag
  int unclassifiedBoundaryTriangles = 0;  ///< triangles with < 2 tets not on a model face
};

/// Computes the report over all live tets and triangles of `mesh`.
QualityReport computeQualityReport(const mesh::Mesh& mesh, const QualityOptions& options = {});

/// The report as JSON (stable key order, for scripts and golden statistics).
std::string toJson(const QualityReport& report);

/// The report as aligned text for a terminal, with the dihedral histogram as bars.
std::string toText(const QualityReport& report);

}  // namespace galm::io
