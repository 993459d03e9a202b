// galm-bench-collisions: how the cost of the collision check of the layer stage (thesis
// 8.1, LayerCollisions.h) grows with the number N of exposed faces. Model: two boxes 0.1
// apart in a box (model::makeTwoBoxesInBox), layers of 10 on the boxes (first 0.002,
// total 0.12, thicker than the gap: the repair has work to do). Per wall size h the layer
// stage runs once, then the whole check of its exposed faces (the layer tops and the
// model faces without layers, with the clearance the stage uses) is timed, and, in the
// same run, a baseline that is N log N by construction: sorting the faces' boxes by their
// lower x (std::sort). The figures that mean something are the ratios: check / sort should
// stay flat as N grows if the check is N log N.
//
//   galm-bench-collisions [--sizes 0.1,0.05,0.025]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "attrib/AttributeSet.h"
#include "layers/LayerCells.h"
#include "layers/LayerCollisions.h"
#include "layers/LayerGrowth.h"
#include "model/Construct.h"
#include "surface/SurfaceMesher.h"

using namespace galm;

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Repeats f until at least `seconds` have passed; the mean time of one call.
template <class F>
double timeIt(F&& f, double seconds = 0.5) {
  int n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  do f(), ++n;
  while (since(t0) < seconds);
  return since(t0) / n;
}

const char* kLayers = R"(
faces:
  - select: {inside: [-1.06, -0.51, -0.51, 1.06, 0.51, 0.51]}
    layers: {first: 0.002, count: 10, total: 0.12}
)";

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> sizes = {0.1, 0.05, 0.025};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--sizes" && i + 1 < argc) {
      sizes.clear();
      std::stringstream ss(argv[++i]);
      for (std::string s; std::getline(ss, s, ',');) {
        double h = 0;
        try {
          h = std::stod(s);
        } catch (const std::exception&) {
        }
        if (!(h > 0)) {
          std::fprintf(stderr, "galm-bench-collisions: bad size '%s'\n", s.c_str());
          return 2;
        }
        sizes.push_back(h);
      }
    } else {
      std::fprintf(stderr, "usage: galm-bench-collisions [--sizes 0.1,0.05,0.025]\n");
      return 2;
    }
  }
  const model::Model m = model::makeTwoBoxesInBox(0.1, 2.0);
  const attrib::AttributeSet set = attrib::parseAttributes(kLayers, "bench.yaml", m);
  std::set<int> walls;  // the boxes' faces: size h; the outer box's: 0.5
  for (int f = 0; f < m.count(2); ++f)
    if (m.centroid(EntityId{2, f}).cwiseAbs().maxCoeff() < 1.5) walls.insert(f);
  const layers::LayerOptions options;

  std::printf("galm-bench-collisions: two boxes 0.1 apart in a box, layers first 0.002, 10 "
              "layers, total 0.12; check = the whole collision check of the exposed faces "
              "(clearance %g); sort = std::sort of their boxes by lower x (same run)\n",
              options.clearance);
  std::printf("%7s %9s %9s %10s %10s %11s %11s %7s %7s %8s %10s\n", "h", "N faces", "pairs",
              "check s", "sort s", "check/sort", "check/NlogN", "rounds", "1st pr",
              "layers s", "rechecked");
  double firstPerNLogN = 0;
  for (double h : sizes) {
    surface::SurfaceOptions so;
    so.size = h;
    so.elementsPerCircle = 0;
    for (int f = 0; f < m.count(2); ++f)
      if (!walls.count(f)) so.faceSizes[f] = std::max(0.5, h);
    mesh::Mesh mesh = surface::meshSurface(m, so);
    auto t0 = std::chrono::steady_clock::now();
    const layers::LayerResult r = layers::growLayers(mesh, m, layers::layerSpecsOf(set), options);
    const double layerSeconds = since(t0);

    // The exposed faces the volume fill gets, as the stage checks them.
    std::vector<layers::CheckedTriangle> faces;
    for (const layers::ExposedFace& e : r.exposed) {
      layers::CheckedTriangle t;
      const auto vs = mesh.vertices(e.face);
      for (int k = 0; k < 3; ++k) t.points[k] = mesh.point(vs[k]), t.nodes[k] = vs[k].index;
      t.clearance = options.clearance * std::max({(t.points[1] - t.points[0]).norm(),
                                                  (t.points[2] - t.points[1]).norm(),
                                                  (t.points[0] - t.points[2]).norm()});
      faces.push_back(t);
    }
    const std::set<FaceUse> layered(r.layeredUses.begin(), r.layeredUses.end());
    for (mesh::Entity t : mesh.entities(2)) {
      const EntityId on = mesh.classification(t);
      if (on.dim != 2 || layered.count(FaceUse{on.tag, -1}) || layered.count(FaceUse{on.tag, +1}))
        continue;
      layers::CheckedTriangle c;
      const auto vs = mesh.vertices(t);
      for (int k = 0; k < 3; ++k) c.points[k] = mesh.point(vs[k]), c.nodes[k] = vs[k].index;
      faces.push_back(c);
    }
    size_t pairs = 0;
    const double check = timeIt([&] { pairs = layers::findIntersectingTriangles(faces).size(); });
    std::vector<double> keys;
    for (const auto& f : faces) keys.push_back(std::min({f.points[0].x(), f.points[1].x(), f.points[2].x()}));
    std::mt19937 rng(1);
    std::shuffle(keys.begin(), keys.end(), rng);
    const double sort = timeIt([&] {
      std::vector<double> k = keys;
      std::sort(k.begin(), k.end());
    });
    const double n = double(faces.size());
    const double perNLogN = check / (n * std::log2(n));
    if (firstPerNLogN == 0) firstPerNLogN = perNLogN;
    std::printf("%7.4g %9zu %9zu %10.4f %10.5f %11.1f %11.2f %7d %7d %8.2f %10d\n", h,
                faces.size(), pairs, check, sort, check / sort, perNLogN / firstPerNLogN,
                r.collisions.rounds, r.collisions.firstPairs, layerSeconds,
                r.collisions.recheckedFaces);
    std::fflush(stdout);
  }
  std::printf("\ncheck/NlogN: seconds per N log2 N relative to the first row (flat: N log N); "
              "pairs: colliding pairs in the final faces (0: the repair cleared them)\n");
  return 0;
}
