// galm-bench-thin: how the cost of `thicken` (thesis ch. 11-13: the opposite vertex
// search, the rebuild of a thin body as stacked wedges, the measures before and after)
// grows with the number N of boundary vertices, against a baseline measured in the same
// run on the same model: the TetGen fill that made the isotropic mesh thicken starts from.
// Model: a washer 1 thick (radii 10 and 30, model::makeRing), meshed at each size h, then
// refined to 4 elements through. The figures that mean something are the ratios:
// thicken / fill, and thicken time per N log2 N relative to the first row (flat: N log N).
// Then a part thin and thick in one solid (model::makeBossedBox: walls 0.3 thick, thick
// corner bosses), meshed by `galm mesh` with a thickness request at each size (its thin walls
// grow thin-wall layers, driver/ThinWallLayers.h), against the same pipeline without the
// request in the same run: the ratio of the two, and the thickened run's time per output
// tet relative to its first row (flat: linear in the mesh).
//
//   galm-bench-thin [--sizes 4,2,1,0.5] [--casting-sizes 0.4,0.28,0.2] [--through 4]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <memory>

#include "attrib/AttributeSet.h"
#include "driver/Pipeline.h"
#include "model/Construct.h"
#include "thin/Thicken.h"

using namespace galm;

int main(int argc, char** argv) {
  std::vector<double> sizes{4, 2, 1, 0.5}, castingSizes{0.4, 0.28, 0.2};
  int through = 4;
  auto list = [](const char* text) {
    std::vector<double> out;
    std::stringstream s(text);
    for (std::string x; std::getline(s, x, ',');) out.push_back(std::stod(x));
    return out;
  };
  for (int i = 1; i + 1 < argc; i += 2) {
    std::string a = argv[i];
    if (a == "--sizes") {
      sizes = list(argv[i + 1]);
    } else if (a == "--casting-sizes") {
      castingSizes = list(argv[i + 1]);
    } else if (a == "--through") {
      through = std::stoi(argv[i + 1]);
    } else {
      std::fprintf(stderr, "usage: galm-bench-thin [--sizes 4,2,1,0.5] [--casting-sizes 0.4,0.28,0.2] [--through 4]\n");
      return 2;
    }
  }
  model::Model washer = model::makeRing(10, 30, 1);
  std::printf("%7s %9s %9s %9s %9s %9s %11s %11s %9s\n", "h", "N bverts", "tets in", "tets out",
              "fill s", "thicken s", "thick/fill", "per NlogN", "deficient");
  double first = 0;
  for (double h : sizes) {
    driver::PipelineOptions opt;
    opt.surface.size = h;
    driver::PipelineResult r = driver::runPipeline(washer, opt);
    thin::ThickenOptions o;
    o.through = through;
    auto t0 = std::chrono::steady_clock::now();
    thin::ThickenReport rep = thin::thicken(r.mesh, washer, o);
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double n = rep.before.startVertices;
    double perNlogN = s / (n * std::log2(n));
    if (first == 0) first = perNlogN;
    std::printf("%7.3g %9.0f %9d %9d %9.3f %9.3f %11.2f %11.2f %9d\n", h, n, rep.before.tets,
                rep.after.tets, r.times.volume, s, s / r.times.volume, perNlogN / first,
                rep.after.deficient);
    std::fflush(stdout);
  }
  // Thin and thick in one solid.
  const model::Model box = model::makeBossedBox(6, 4, 2.5, 0.3, 0.8);
  std::printf("\nbossed box (walls 0.3, thick bosses), galm mesh with thickness: %d\n", through);
  std::printf("%7s %9s %9s %9s %9s %11s %11s %9s %9s\n", "h", "plain tets", "tets out", "plain s",
              "thin s", "thin/plain", "per tet", "deficient", "of");
  const std::shared_ptr<attrib::AttributeSet> request = std::make_shared<attrib::AttributeSet>(
      attrib::parseAttributes("thickness:\n  - select: all\n    elements: " + std::to_string(through) + "\n",
                              "bench.yaml", box));
  double firstPerTet = 0;
  for (double h : castingSizes) {
    driver::PipelineOptions plain;
    plain.surface.size = h;
    auto t0 = std::chrono::steady_clock::now();
    const driver::PipelineResult p = driver::runPipeline(box, plain);
    const double sp = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    driver::PipelineOptions thick = plain;
    thick.attributes = request;
    t0 = std::chrono::steady_clock::now();
    const driver::PipelineResult r = driver::runPipeline(box, thick);
    const double st = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int tets = r.mesh.count(mesh::Topo::Tet);
    const double perTet = st / tets;
    if (firstPerTet == 0) firstPerTet = perTet;
    const thin::ThicknessStats& after = r.thickness.at(0).after;
    std::printf("%7.3g %9d %9d %9.3f %9.3f %11.2f %11.2f %9d %9d\n", h, p.mesh.count(mesh::Topo::Tet), tets,
                sp, st, st / sp, perTet / firstPerTet, after.deficient, after.withOpposite);
    std::fflush(stdout);
  }
  return 0;
}
