// galm-bench: galm's surface + volume stages against Gmsh's own mesher on the same model,
// in the same run, at the same uniform size (galm's curvature sizing and volume-accuracy
// refinement are switched off so that both mesh the same thing). Prints, per model and
// size, times, element counts and the ratios galm / Gmsh, and for the size sweep the time
// per tet, whose growth shows the cost's order (N log N or worse).
//
//   galm-bench MODEL [MODEL...] [--sizes a,b,c]   (sizes as fractions of the diagonal)
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "common/Error.h"
#include "driver/Pipeline.h"
#include "model/Model.h"
#include "surface/GmshBaseline.h"

using namespace galm;

int main(int argc, char** argv) {
  std::vector<std::string> files;
  std::vector<double> fractions = {1.0 / 20, 1.0 / 40, 1.0 / 80};
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--sizes" && i + 1 < argc) {
      fractions.clear();
      std::stringstream ss(argv[++i]);
      for (std::string s; std::getline(ss, s, ',');) fractions.push_back(std::stod(s));
    } else {
      files.push_back(a);
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: galm-bench MODEL [MODEL...] [--sizes 0.05,0.025]\n");
    return 2;
  }
  std::printf("%-28s %9s %9s %9s %9s %9s %9s %8s %8s %10s\n", "model", "size", "galm tets",
              "gmsh tets", "galm s", "gmsh s", "tets/s", "t ratio", "n ratio", "us/tet");
  try {
    for (const std::string& file : files) {
      model::Model model = model::Model::load(file);
      const double diag = model.boundingBox().diagonal();
      std::string name = file.substr(file.find_last_of('/') + 1);
      for (double f : fractions) {
        const double h = f * diag;
        driver::PipelineOptions opt;
        opt.surface.size = h;
        opt.surface.elementsPerCircle = 0;
        opt.volumeTolerance = 0;
        driver::PipelineResult g = driver::runPipeline(model, opt);
        surface::BaselineResult b = surface::meshWithGmshAlone(model, h);
        const double galmSeconds = g.times.surface + g.times.volume;
        const double gmshSeconds = b.surfaceSeconds + b.volumeSeconds;
        const int tets = g.mesh.count(mesh::Topo::Tet);
        std::printf("%-28s %9.4g %9d %9zu %9.3f %9.3f %9.0f %8.2f %8.2f %10.2f\n", name.c_str(), h,
                    tets, b.tets, galmSeconds, gmshSeconds, tets / galmSeconds,
                    galmSeconds / gmshSeconds, double(tets) / double(b.tets),
                    1e6 * galmSeconds / tets);
        std::fflush(stdout);
      }
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "galm-bench: %s\n", e.what());
    return 4;
  }
  return 0;
}
