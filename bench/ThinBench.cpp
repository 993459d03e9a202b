// galm-bench-thin: how the cost of `thicken` (thesis ch. 11-13: the opposite vertex
// search, the rebuild of a thin body as stacked wedges, the measures before and after)
// grows with the number N of boundary vertices, against a baseline measured in the same
// run on the same model: the TetGen fill that made the isotropic mesh thicken starts from.
// Model: a washer 1 thick (radii 10 and 30, model::makeRing), meshed at each size h, then
// refined to 4 elements through. The figures that mean something are the ratios:
// thicken / fill, and thicken time per N log2 N relative to the first row (flat: N log N).
//
//   galm-bench-thin [--sizes 4,2,1,0.5] [--through 4]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "driver/Pipeline.h"
#include "model/Construct.h"
#include "thin/Thicken.h"

using namespace galm;

int main(int argc, char** argv) {
  std::vector<double> sizes{4, 2, 1, 0.5};
  int through = 4;
  for (int i = 1; i + 1 < argc; i += 2) {
    std::string a = argv[i];
    if (a == "--sizes") {
      sizes.clear();
      std::stringstream s(argv[i + 1]);
      for (std::string x; std::getline(s, x, ',');) sizes.push_back(std::stod(x));
    } else if (a == "--through") {
      through = std::stoi(argv[i + 1]);
    } else {
      std::fprintf(stderr, "usage: galm-bench-thin [--sizes 4,2,1,0.5] [--through 4]\n");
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
  return 0;
}
