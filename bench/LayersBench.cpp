// galm-bench-layers: galm's boundary layer stage against Gmsh's own extrudeBoundaryLayer, on
// the same surface mesh with the same layer spec, in the same run (these machines are noisy,
// so the figures that mean something are the ratios galm / Gmsh of one run).
//
// Models: a sphere in a box and a cube in a box (model/Construct.h), the body of size
// L = 2 (sphere diameter, cube edge) in the box [-3, 3]^3. Per model and surface size h
// (a fraction of L) the wall faces get size h and the box faces max(L/2, h); the surface
// mesh is made once (galm's surface stage: Gmsh, uniform sizes, no curvature sizing) and
//  - galm: runPipeline with an attribute set asking for layers on the body's faces and
//    strictLayers, so that a layer stage that cannot grow the layers says so;
//  - Gmsh: the same triangles as discrete surfaces, geo::extrudeBoundaryLayer with the same
//    cumulative heights (one element per layer, prisms split into tets), then its Delaunay
//    fill between the layer top and the box (surface/GmshBaseline.h).
//
//   galm-bench-layers [--sizes 0.25,0.125,0.0625] [--models sphere,cube]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "attrib/AttributeSet.h"
#include "attrib/SpacingLaws.h"
#include "common/Error.h"
#include "common/Log.h"
#include "driver/Pipeline.h"
#include "model/Construct.h"
#include "model/Model.h"
#include "surface/GmshBaseline.h"
#include "surface/SurfaceMesher.h"

using namespace galm;

namespace {

constexpr double kBodySize = 2.0;  // L: sphere diameter, cube edge
constexpr double kBoxHalfWidth = 3.0;
// Layer spec, as fractions of L: 5 geometric layers from 0.01 L to a total of 0.1 L
// (ratio about 1.36); the total is a tenth of the gap between body and box, so the layers
// of a convex body cannot collide.
constexpr double kFirst = 0.01 * kBodySize, kTotal = 0.1 * kBodySize;
constexpr int kCount = 5;

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Progress lines go to stderr and are kept, to tell which stage a failure came from.
class TeeToStderr : public std::streambuf {
 public:
  std::string text;

 protected:
  int overflow(int c) override {
    if (c != traits_type::eof()) {
      text.push_back(char(c));
      std::fputc(c, stderr);
    }
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    text.append(s, size_t(n));
    std::fwrite(s, 1, size_t(n), stderr);
    return n;
  }
};

bool hasLineStarting(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) return true;
  return false;
}

// The pipeline logs "stage: summary (s)" when a stage ends; a Meshing error after the
// surface line and before any later stage's line came from the layer stage.
bool failedInLayerStage(const Error& e, const std::string& log) {
  return e.kind() == ErrorKind::Meshing && hasLineStarting(log, "surface:") &&
         !hasLineStarting(log, "layers:") && !hasLineStarting(log, "volume:") &&
         !hasLineStarting(log, "check:");
}

struct Case {
  std::string name;
  model::Model model;
};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> fractions = {1.0 / 4, 1.0 / 8, 1.0 / 16};
  std::vector<std::string> names = {"sphere", "cube"};
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if ((a == "--sizes" || a == "--models") && i + 1 < argc) {
      std::stringstream ss(argv[++i]);
      if (a == "--sizes") fractions.clear(); else names.clear();
      for (std::string s; std::getline(ss, s, ',');) {
        if (a == "--models") {
          names.push_back(s);
          continue;
        }
        try {
          fractions.push_back(std::stod(s));
        } catch (const std::exception&) {
          fractions.push_back(0);
        }
        if (!(fractions.back() > 0)) {
          std::fprintf(stderr, "galm-bench-layers: bad size '%s'\n", s.c_str());
          return 2;
        }
      }
    } else {
      std::fprintf(stderr,
                   "usage: galm-bench-layers [--sizes 0.25,0.125,0.0625] [--models sphere,cube]\n"
                   "  sizes: wall surface sizes as fractions of the body size L = 2\n");
      return 2;
    }
  }

  attrib::LayerParams params;
  params.first = kFirst;
  params.total = kTotal;
  params.count = kCount;
  const attrib::LayerStack stack = attrib::resolveLayers(params);
  const std::vector<double> heights = stack.heights();
  // Layers on the faces of the body, which lies in [-L/2, L/2]^3 (the box faces at 3 do not).
  const double a = 0.5 * kBodySize * 1.01;
  std::ostringstream yaml;
  yaml << "faces:\n  - select: {inside: [" << -a << ", " << -a << ", " << -a << ", " << a << ", "
       << a << ", " << a << "]}\n    layers: {first: " << kFirst << ", count: " << kCount
       << ", total: " << kTotal << ", law: geometric}\n";

  std::printf("galm-bench-layers: body size L = %g in the box [-%g, %g]^3; wall size h = L x "
              "fraction, box faces max(L/2, h)\n",
              kBodySize, kBoxHalfWidth, kBoxHalfWidth);
  std::printf("layers: first %g, total %g, %d layers, geometric ratio %.4f; heights", stack.first,
              stack.total, stack.count, stack.ratio);
  for (double h : heights) std::printf(" %.4g", h);
  std::printf("\n");
  std::printf("surface: one mesh per row (galm's surface stage: Gmsh Frontal-Delaunay, uniform "
              "sizes, curvature sizing off), used by both\n");
  std::printf("galm: runPipeline, strictLayers, volume tolerance 0, default TetGen options; "
              "total = whole runPipeline wall time (surface, layers, volume, check)\n");
  std::printf("gmsh: geo::extrudeBoundaryLayer on the same triangles (discrete surface, 1 "
              "element per layer, not recombined: 3 tets per prism), Delaunay fill; extrude s = "
              "extrusion + layer meshing; total = surface + transfer + extrude + fill\n");
  std::printf("ratios: galm / gmsh (layer stage time, total time)\n\n");
  std::printf("%-7s %7s %7s %8s %10s %8s %10s %8s %9s %10s %8s %9s %7s %7s %7s\n", "model",
              "h", "wall tr", "surf tr", "galm ltets", "galm l s", "galm lt/s", "galm s",
              "galm tets", "gmsh lels", "gmsh x s", "gmsh tets", "gmsh s", "l ratio", "t ratio");
  std::fflush(stdout);

  int status = 0;
  for (const std::string& name : names) {
    if (name != "sphere" && name != "cube") {
      std::fprintf(stderr, "galm-bench-layers: unknown model '%s' (sphere, cube)\n", name.c_str());
      return 2;
    }
    Case c{name, name == "sphere" ? model::makeSphereInBox(0.5 * kBodySize, kBoxHalfWidth)
                                  : model::makeCubeInBox(0.5 * kBodySize, kBoxHalfWidth)};
    std::set<int> wall;
    for (int f = 0; f < c.model.count(2); ++f)
      if (c.model.centroid(EntityId{2, f}).norm() < 0.5 * kBoxHalfWidth) wall.insert(f);
    auto attributes = std::make_shared<const attrib::AttributeSet>(
        attrib::parseAttributes(yaml.str(), "bench-layers.yaml", c.model));

    for (double fraction : fractions) {
      const double h = fraction * kBodySize;
      std::fprintf(stderr, "[%s h=%g] surface\n", name.c_str(), h);
      surface::SurfaceOptions so;
      so.size = h;
      so.elementsPerCircle = 0;
      for (int f = 0; f < c.model.count(2); ++f)
        if (!wall.count(f)) so.faceSizes[f] = std::max(0.5 * kBodySize, h);

      // The surface mesh both use.
      auto t0 = std::chrono::steady_clock::now();
      mesh::Mesh surfaceMesh;
      try {
        surfaceMesh = surface::meshSurface(c.model, so);
      } catch (const Error& e) {
        std::printf("%-7s %7.4g surface: failed: %s\n", name.c_str(), h, e.what());
        status = 4;
        continue;
      }
      const double surfaceSeconds = since(t0);
      int wallTriangles = 0, surfaceTriangles = 0;
      for (mesh::Entity t : surfaceMesh.entities(2)) {
        if (surfaceMesh.classification(t).dim != 2) continue;
        ++surfaceTriangles;
        if (wall.count(surfaceMesh.classification(t).tag)) ++wallTriangles;
      }

      // galm
      std::fprintf(stderr, "[%s h=%g] galm\n", name.c_str(), h);
      driver::PipelineOptions opt;
      opt.surface = so;
      opt.volumeTolerance = 0;
      opt.attributes = attributes;
      opt.strictLayers = true;
      TeeToStderr tee;
      std::ostream logStream(&tee);
      std::string galmFailure;
      std::string galmCells[5] = {"-", "-", "-", "-", "-"};
      double galmLayerSeconds = 0, galmTotal = 0;
      t0 = std::chrono::steady_clock::now();
      try {
        driver::PipelineResult g = driver::runPipeline(c.model, opt, Logger(&logStream));
        galmTotal = since(t0);
        int layerTets = 0, galmSurface = 0;
        for (mesh::Entity t : g.mesh.entities(3))
          if (t.index < int(g.layerOfTet.size()) && g.layerOfTet[t.index] >= 0) ++layerTets;
        for (mesh::Entity t : g.mesh.entities(2))
          if (g.mesh.classification(t).dim == 2) ++galmSurface;
        if (galmSurface != surfaceTriangles)
          std::fprintf(stderr, "warning: galm's pipeline made %d surface triangles, the shared "
                       "mesh has %d\n", galmSurface, surfaceTriangles);
        galmLayerSeconds = g.times.layers;
        galmCells[0] = std::to_string(layerTets);
        galmCells[1] = fmt("%.3f", galmLayerSeconds);
        galmCells[2] = galmLayerSeconds > 0 ? fmt("%.0f", layerTets / galmLayerSeconds) : "-";
        galmCells[3] = fmt("%.3f", galmTotal);
        galmCells[4] = std::to_string(g.mesh.count(mesh::Topo::Tet));
        if (layerTets == 0) {
          galmFailure = "galm layers: failed: no layer tets";
          galmLayerSeconds = 0;
        }
      } catch (const Error& e) {
        if (failedInLayerStage(e, tee.text)) {
          galmFailure = std::string("galm layers: failed: ") + e.what();
        } else {
          galmFailure = std::string("galm: failed: ") + e.what();
          status = 4;
        }
      }

      // Gmsh
      std::fprintf(stderr, "[%s h=%g] gmsh\n", name.c_str(), h);
      std::string gmshFailure;
      std::string gmshCells[4] = {"-", "-", "-", "-"};
      double gmshExtrusion = 0, gmshTotal = 0;
      try {
        surface::LayerBaselineResult b = surface::layersWithGmsh(surfaceMesh, wall, heights);
        gmshExtrusion = b.extrusionSeconds;
        gmshTotal = surfaceSeconds + b.transferSeconds + b.extrusionSeconds + b.fillSeconds;
        gmshCells[0] = std::to_string(b.layerElements);
        gmshCells[1] = fmt("%.3f", gmshExtrusion);
        gmshCells[2] = std::to_string(b.layerElements + b.fillTets);
        gmshCells[3] = fmt("%.3f", gmshTotal);
        // Layers grown the wrong way or overlapping show as a volume off the region's.
        const double cad = c.model.measure(EntityId{3, 0});
        if (std::abs(b.tetVolume - cad) > 0.01 * cad)
          gmshFailure = "gmsh: failed: its tets cover " + fmt("%.6g", b.tetVolume) +
                        " instead of the region's volume " + fmt("%.6g", cad);
      } catch (const Error& e) {
        gmshFailure = std::string("gmsh: failed: ") + e.what();
      }

      const bool both = galmFailure.empty() && gmshFailure.empty();
      std::printf("%-7s %7.4g %7d %8d %10s %8s %10s %8s %9s %10s %8s %9s %7s %7s %7s\n",
                  name.c_str(), h, wallTriangles, surfaceTriangles, galmCells[0].c_str(),
                  galmCells[1].c_str(), galmCells[2].c_str(), galmCells[3].c_str(),
                  galmCells[4].c_str(), gmshCells[0].c_str(), gmshCells[1].c_str(),
                  gmshCells[2].c_str(), gmshCells[3].c_str(),
                  both && gmshExtrusion > 0 ? fmt("%.2f", galmLayerSeconds / gmshExtrusion).c_str()
                                            : "-",
                  both && gmshTotal > 0 ? fmt("%.2f", galmTotal / gmshTotal).c_str() : "-");
      if (!galmFailure.empty()) std::printf("  %s\n", galmFailure.c_str());
      if (!gmshFailure.empty()) std::printf("  %s\n", gmshFailure.c_str());
      std::fflush(stdout);
    }
  }
  return status;
}
