// galm-bench-perf: where a whole `galm mesh` run spends its time and memory, against the two
// baselines measured in the same run on the same input (these machines are noisy, so the
// figures that mean something are the ratios):
//  - TetGen alone on the fill's own input (the cavity galm hands it, with galm's switches),
//  - Gmsh's extrudeBoundaryLayer on galm's own surface mesh with the same layer heights.
// Each run is its own process, so that its peak memory (the kernel's maximum resident set
// size of the process, from wait4) is its own.
//
//   galm-bench-perf [--galm PATH] [--cases sphere50k,sphere200k,sphere800k,engine_block]
//                   [--external DIR] [--threads N] [--repeat N] [--work DIR] [--plain]
//
// --repeat N runs each case's job and baselines N times in turn and prints each column's
// median: on this machine TetGen alone on the engine block's cavity took 3.8-5.0 s in
// runs minutes apart, so a single run's ratio moves by a seventh.
// Cases: a sphere of diameter 2 in the box [-3, 3]^3 at about 50k, 200k and 800k wall
// triangles (wall size from the triangle count, box faces size 1), with 5 layers from 0.02
// to a total of 0.2; the engine block (from --external, default ../shared/cases/external
// beside the source tree) with layers {first 0.01, count 5, total 0.2} on every face.
// --galm runs another galm binary; --plain passes it only the case's options (an older build,
// the "before" of a change, has no --threads or dump options), so the baseline columns stay
// empty.
#include <sys/resource.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <tetgen.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "attrib/SpacingLaws.h"
#include "common/Error.h"
#include "common/HugePages.h"
#include "model/Construct.h"
#include "model/Model.h"
#include "surface/GmshBaseline.h"
#include "surface/MshFile.h"

using namespace galm;
namespace fs = std::filesystem;

namespace {

// The layer spec of every case: 5 geometric layers, first and total as below.
constexpr int kLayerCount = 5;
// Sphere cases: the body (diameter 2) and its layers, as in galm-bench-layers.
constexpr double kSphereRadius = 1.0, kBoxHalfWidth = 3.0, kSphereFirst = 0.02, kSphereTotal = 0.2;
// Wall triangles of the sphere at wall size h are about kTrianglesAtUnitSize / h^2 (its
// area over an equilateral triangle's, 4 pi / (sqrt(3)/4 h^2), with Gmsh's fill factor as
// measured once at h = 0.024: 51,962 triangles).
constexpr double kTrianglesAtUnitSize = 51962 * 0.024 * 0.024;
// The engine block's layers (the issue's run).
constexpr double kBlockFirst = 0.01, kBlockTotal = 0.2;

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One child process: its exit status, wall time, peak memory and output.
struct Run {
  int status = -1;     // exit code, or 128 + signal
  double seconds = 0;  // wall clock
  double peakMB = 0;   // ru_maxrss of the child
  std::string output;  // stdout and stderr
};

Run runChild(const std::vector<std::string>& argv, const fs::path& log) {
  Run r;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    std::perror(args[0]);
    _exit(127);
  }
  int wstatus = 0;
  rusage usage{};
  wait4(pid, &wstatus, 0, &usage);
  r.seconds = since(t0);
  r.peakMB = double(usage.ru_maxrss) / 1024.0;
  r.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  r.output = s.str();
  return r;
}

// galm's stage lines: "name: summary (1.23 s)" or "(1.23 s, peak 456 MB)".
struct Stage {
  std::string summary;
  double seconds = 0;
};

std::map<std::string, Stage> stagesOf(const std::string& log) {
  std::map<std::string, Stage> out;
  static const std::regex line(R"(^([a-z]+): (.*) \(([0-9.]+) s(, peak [0-9]+ MB)?\)$)");
  std::istringstream in(log);
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (std::regex_match(l, m, line)) out[m[1]] = Stage{m[2], std::stod(m[3])};
  }
  return out;
}

// The first integer before `word` in `text` ("2015113 layer tets" -> 2015113).
double countBefore(const std::string& text, const std::string& word) {
  std::smatch m;
  if (std::regex_search(text, m, std::regex(R"(([0-9]+) )" + word))) return std::stod(m[1]);
  return 0;
}

// The median of v (the mean of the middle two for an even count); 0 for none.
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

struct Case {
  std::string name;
  fs::path model;
  fs::path attributes;
  std::vector<std::string> options;  // further galm mesh options
  std::set<int> wallFaces;           // for Gmsh's extrusion; empty: no Gmsh baseline
  std::string noGmsh;                // why there is no Gmsh baseline
  std::vector<double> heights;       // cumulative layer heights
};

std::vector<double> heightsOf(double first, double total) {
  attrib::LayerParams p;
  p.first = first;
  p.total = total;
  p.count = kLayerCount;
  return attrib::resolveLayers(p).heights();
}

Case sphereCase(const std::string& name, double wallTriangles, const fs::path& work) {
  Case c;
  c.name = name;
  const double h = std::sqrt(kTrianglesAtUnitSize / wallTriangles);
  model::Model m = model::makeSphereInBox(kSphereRadius, kBoxHalfWidth);
  c.model = work / "sphere_in_box.brep";
  if (!fs::exists(c.model)) model::writeBrep(m, c.model.string());
  for (int f = 0; f < m.count(2); ++f)
    if (m.centroid(EntityId{2, f}).norm() < 0.5 * kBoxHalfWidth) c.wallFaces.insert(f);
  c.attributes = work / (name + ".yaml");
  const double a = kSphereRadius * 1.01;
  std::ofstream(c.attributes) << "faces:\n  - select: {inside: [" << -a << ", " << -a << ", " << -a << ", " << a
                              << ", " << a << ", " << a << "]}\n    size: " << h << "\n    layers: {first: "
                              << kSphereFirst << ", count: " << kLayerCount << ", total: " << kSphereTotal
                              << ", law: geometric}\n";
  c.options = {"--size", fmt("%.17g", std::max(1.0, h)), "--elements-per-circle", "0"};
  c.heights = heightsOf(kSphereFirst, kSphereTotal);
  return c;
}

Case engineBlockCase(const fs::path& external, const fs::path& work) {
  Case c;
  c.name = "engine_block";
  c.model = external / "engine_block.stp";
  c.attributes = work / "engine_block.yaml";
  std::ofstream(c.attributes) << "faces:\n  - select: all\n    layers: {first: " << kBlockFirst << ", count: "
                              << kLayerCount << ", total: " << kBlockTotal << "}\n";
  c.noGmsh = "Gmsh's extrudeBoundaryLayer needs a closed wall around a body in a box";
  c.heights = heightsOf(kBlockFirst, kBlockTotal);
  return c;
}

// --tetgen-alone BASE SWITCHES: TetGen on galm's dumped fill input; prints tets and seconds.
int tetgenAlone(const std::string& base, const std::string& switches) {
  tetgenio in, out;
  std::vector<char> b(base.begin(), base.end());
  b.push_back('\0');
  if (!in.load_plc(b.data(), int(tetgenbehavior::POLY))) {
    std::fprintf(stderr, "cannot read %s.poly\n", base.c_str());
    return 3;
  }
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  const auto t0 = std::chrono::steady_clock::now();
  try {
    tetrahedralize(sw.data(), &in, &out);
  } catch (int code) {
    std::fprintf(stderr, "TetGen failed with code %d\n", code);
    return 4;
  }
  std::printf("tetgen: %d tets (%.3f s)\n", out.numberoftetrahedra, since(t0));
  return 0;
}

// --gmsh-extrusion SURFACE.msh FACES HEIGHTS: Gmsh's boundary layer on galm's surface.
int gmshExtrusion(const std::string& surface, const std::string& faces, const std::string& heights) {
  std::set<int> wall;
  std::vector<double> h;
  std::stringstream fs(faces), hs(heights);
  for (std::string s; std::getline(fs, s, ',');) wall.insert(std::stoi(s));
  for (std::string s; std::getline(hs, s, ',');) h.push_back(std::stod(s));
  try {
    const surface::MshContents c = surface::readMsh(surface);
    const surface::LayerBaselineResult r = surface::layersWithGmsh(c.mesh, wall, h, /*withFill=*/false);
    std::printf("gmsh: %zu layer elements (%.3f s)\n", r.layerElements, r.extrusionSeconds);
  } catch (const Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 4;
  }
  return 0;
}

std::string join(const std::set<int>& v) {
  std::string s;
  for (int x : v) s += (s.empty() ? "" : ",") + std::to_string(x);
  return s;
}

std::string join(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + fmt("%.17g", x);
  return s;
}

// "12.3" or "-" when the value is missing.
std::string cell(double v, const char* f = "%.2f") { return v > 0 ? fmt(f, v) : "-"; }

}  // namespace

int main(int argc, char** argv) {
  // The baselines run with the allocator galm runs with (huge pages where galm asks for
  // them): they are children of this process and inherit its environment.
  useHugePages(argv);
  if (argc == 4 && std::string(argv[1]) == "--tetgen-alone") return tetgenAlone(argv[2], argv[3]);
  if (argc == 5 && std::string(argv[1]) == "--gmsh-extrusion") return gmshExtrusion(argv[2], argv[3], argv[4]);

  const fs::path self = fs::canonical("/proc/self/exe");
  fs::path galm = self.parent_path().parent_path() / "apps" / "galm";
  std::vector<std::string> caseNames = {"sphere50k", "sphere200k", "sphere800k", "engine_block"};
  fs::path external = fs::path(GALM_SOURCE_DIR) / ".." / "shared" / "cases" / "external";
  fs::path work = fs::temp_directory_path() / "galm-bench-perf";
  std::string threads = "1";
  bool plain = false;
  int repeat = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--galm") galm = value();
      else if (a == "--cases") {
        caseNames.clear();
        std::stringstream s(value());
        for (std::string n; std::getline(s, n, ',');) caseNames.push_back(n);
      } else if (a == "--external") external = value();
      else if (a == "--threads") threads = value();
      else if (a == "--work") work = value();
      else if (a == "--plain") plain = true;
      else if (a == "--repeat") {
        repeat = std::stoi(value());
        if (repeat < 1) throw std::runtime_error("--repeat needs a count of at least 1");
      }
      else throw std::runtime_error("unknown option " + a);
    } catch (const std::exception& e) {
      std::fprintf(stderr,
                   "galm-bench-perf: %s\nusage: galm-bench-perf [--galm PATH] [--cases sphere50k,sphere200k,"
                   "sphere800k,engine_block] [--external DIR] [--threads N] [--repeat N] [--work DIR] [--plain]\n",
                   e.what());
      return 2;
    }
  }
  fs::create_directories(work);

  std::printf("galm-bench-perf: %s mesh, %s; each run its own process (peak = its maximum resident set)\n",
              galm.c_str(), plain ? "no further options" : ("--threads " + threads).c_str());
  std::printf("stage columns: seconds (and tets/s: layer tets for layers, fill tets for volume, all tets for "
              "check and write); tetgen: TetGen alone on galm's fill input with galm's switches; gmsh: "
              "extrudeBoundaryLayer on galm's surface mesh, same heights; tg B/t and gx B/e: their own peak memory "
              "per tet / layer element; tg in: TetGen's own time inside galm's volume stage (its 'tetgen:' line), "
              "the same run's baseline, and vol/in the volume stage over it\n\n");
  std::printf("%-12s %7s %8s %8s %7s %15s %15s %14s %14s %7s %8s %6s %8s %6s %6s %6s %6s %8s %6s %6s\n", "case",
              "wall tr", "tets", "layer t", "surf s", "layers s (t/s)", "volume s (t/s)", "check s (t/s)",
              "write s (t/s)", "total s", "peak MB", "B/tet", "tetgen s", "vol/tg", "tg B/t", "tg in", "vol/in",
              "gmsh x s", "lay/gx", "gx B/e");
  std::fflush(stdout);
  int status = 0;
  for (const std::string& name : caseNames) {
    std::optional<Case> c;
    if (name == "sphere50k") c = sphereCase(name, 50e3, work);
    else if (name == "sphere200k") c = sphereCase(name, 200e3, work);
    else if (name == "sphere800k") c = sphereCase(name, 800e3, work);
    else if (name == "engine_block") {
      if (!fs::exists(external / "engine_block.stp")) {
        std::printf("%-12s skipped: %s not found (--external DIR)\n", name.c_str(), (external / "engine_block.stp").c_str());
        continue;
      }
      c = engineBlockCase(external, work);
    } else {
      std::fprintf(stderr, "galm-bench-perf: unknown case '%s'\n", name.c_str());
      return 2;
    }
    const fs::path out = work / (name + ".msh"), surface = work / (name + ".surface.msh"),
                   cavity = work / (name + ".cavity");
    std::vector<std::string> args = {galm.string(), "mesh", c->model.string(), "--attrib", c->attributes.string(),
                                     "-o", out.string()};
    args.insert(args.end(), c->options.begin(), c->options.end());
    if (!plain)
      args.insert(args.end(), {"--threads", threads, "--dump-surface", surface.string(), "--dump-tetgen", cavity.string()});
    // --repeat N: the job and its baselines N times, in turn (galm, TetGen, Gmsh, galm, ...),
    // so that each column's median comes from the same minutes; counts from the first run.
    std::map<std::string, std::vector<double>> stageRuns;
    std::vector<double> peakRuns, tetgenRuns, tetgenByteRuns, gmshRuns, gmshByteRuns;
    std::map<std::string, Stage> st;
    std::string notes, output;
    bool failed = false;
    for (int round = 0; round < repeat && !failed; ++round) {
      std::fprintf(stderr, "[%s] galm (%d of %d)\n", name.c_str(), round + 1, repeat);
      const Run g = runChild(args, work / (name + ".galm.log"));
      if (g.status != 0) {
        std::printf("%-12s galm failed (exit %d): see %s\n", name.c_str(), g.status, (work / (name + ".galm.log")).c_str());
        status = 1;
        failed = true;
        break;
      }
      std::map<std::string, Stage> runStages = stagesOf(g.output);
      {
        // The volume stage without writing the TetGen input that the baseline reads (a run
        // without --dump-tetgen does not write it).
        std::smatch m;
        if (std::regex_search(g.output, m, std::regex(R"(\.poly in ([0-9.]+) s \(switches)")))
          runStages["volume"].seconds -= std::stod(m[1]);
      }
      for (const auto& [stage, value] : runStages) stageRuns[stage].push_back(value.seconds);
      peakRuns.push_back(g.peakMB);
      if (round == 0) st = runStages, output = g.output;
      if (plain) continue;
      std::smatch m;
      std::string switches;
      if (std::regex_search(g.output, m, std::regex(R"(\(switches ([A-Za-z0-9./]+)\))"))) switches = m[1];
      std::fprintf(stderr, "[%s] tetgen alone (%s)\n", name.c_str(), switches.c_str());
      const Run t = runChild({self.string(), "--tetgen-alone", cavity.string(), switches}, work / (name + ".tetgen.log"));
      if (t.status == 0 && std::regex_search(t.output, m, std::regex(R"(([0-9]+) tets \(([0-9.]+) s\))"))) {
        tetgenRuns.push_back(std::stod(m[2]));
        tetgenByteRuns.push_back(t.peakMB * 1.048576e6 / std::max(1.0, std::stod(m[1])));
      } else if (round == 0) {
        notes += " tetgen alone failed (" + (work / (name + ".tetgen.log")).string() + ");";
      }
      if (!c->wallFaces.empty()) {
        std::fprintf(stderr, "[%s] gmsh extrusion\n", name.c_str());
        const Run x = runChild({self.string(), "--gmsh-extrusion", surface.string(), join(c->wallFaces), join(c->heights)},
                               work / (name + ".gmsh.log"));
        if (x.status == 0 && std::regex_search(x.output, m, std::regex(R"(([0-9]+) layer elements \(([0-9.]+) s\))"))) {
          gmshRuns.push_back(std::stod(m[2]));
          gmshByteRuns.push_back(x.peakMB * 1.048576e6 / std::max(1.0, std::stod(m[1])));
        } else if (round == 0) {
          notes += " gmsh extrusion failed (" + (work / (name + ".gmsh.log")).string() + ");";
        }
      } else if (round == 0) {
        notes += " no gmsh: " + c->noGmsh + ";";
      }
    }
    if (failed) continue;
    for (auto& [stage, value] : st) value.seconds = median(stageRuns[stage]);
    const double peakMB = median(peakRuns);
    const double tets = countBefore(st["total"].summary, "tets");
    const double layerTets = countBefore(st["layers"].summary, "layer tets");
    const double fillTets = countBefore(st["volume"].summary, "tets");
    const double wallTriangles = countBefore(output, "triangles, [0-9]+ prisms");
    // bytes per tet / element; 0 where the baseline did not run
    const double tetgenSeconds = median(tetgenRuns), gmshSeconds = median(gmshRuns);
    const double tetgenBytes = median(tetgenByteRuns), gmshBytes = median(gmshByteRuns);
    auto stageCell = [&](const char* s, double n) {
      const double sec = st[s].seconds;
      return sec > 0 ? fmt("%.2f", sec) + " (" + (n > 0 ? fmt("%.0fk", n / sec / 1e3) : "-") + ")" : "-";
    };
    const double tetgenInside = st["tetgen"].seconds;
    std::printf("%-12s %7.0f %8.0f %8.0f %7s %15s %15s %14s %14s %7s %8.0f %6.0f %8s %6s %6s %6s %6s %8s %6s %6s%s\n",
                name.c_str(),
                wallTriangles, tets, layerTets, cell(st["surface"].seconds).c_str(),
                stageCell("layers", layerTets).c_str(), stageCell("volume", fillTets).c_str(),
                stageCell("check", tets).c_str(), stageCell("write", tets).c_str(), cell(st["total"].seconds).c_str(),
                peakMB, tets > 0 ? peakMB * 1.048576e6 / tets : 0.0, cell(tetgenSeconds).c_str(),
                tetgenSeconds > 0 ? fmt("%.2f", st["volume"].seconds / tetgenSeconds).c_str() : "-",
                tetgenBytes > 0 ? fmt("%.0f", tetgenBytes).c_str() : "-", cell(tetgenInside).c_str(),
                tetgenInside > 0 ? fmt("%.2f", st["volume"].seconds / tetgenInside).c_str() : "-",
                cell(gmshSeconds).c_str(),
                gmshSeconds > 0 ? fmt("%.2f", st["layers"].seconds / gmshSeconds).c_str() : "-",
                gmshBytes > 0 ? fmt("%.0f", gmshBytes).c_str() : "-",
                notes.empty() ? "" : ("  #" + notes).c_str());
    std::fflush(stdout);
  }
  return status;
}
