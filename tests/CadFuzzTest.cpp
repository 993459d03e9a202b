// Corrupted CAD files never take galm down. Every STEP, IGES and BREP file in samples/ (or,
// built with GALM_FUZZ_EXTERNAL, in ../shared/cases/external) is truncated at many offsets
// and has bytes overwritten (seeded, so a failure names the variant that reproduces it);
// `galm mesh` on each copy must end in a clean error (exit 3 or 4, one error line naming
// the file, no output file) or a mesh that `galm check` finds valid: never a crash, a hang
// (each run has a time limit) or a partial output file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "CliRun.h"
#include "ScratchDir.h"
#include "model/Model.h"

namespace fs = std::filesystem;
using galm::testing::CliRun;
using galm::testing::ScratchDir;

namespace {

#ifdef GALM_FUZZ_EXTERNAL
const fs::path kFolder = GALM_EXTERNAL_DIR;
constexpr int kTruncations = 6;  // per file: the external parts are large, each run costs
constexpr int kFlipSets = 10;
constexpr int kTimeLimitSeconds = 600;
#else
const fs::path kFolder = GALM_SAMPLES_DIR;
constexpr int kTruncations = 12;
constexpr int kFlipSets = 16;
constexpr int kTimeLimitSeconds = 120;
#endif
// Bytes overwritten per flipped copy (the reproduction used 20).
constexpr int kFlipsPerCopy = 20;
// The mesh size of a run: this share of the uncorrupted model's diagonal (coarse: the point
// is what the reader and the stages do with the damage, not the mesh).
constexpr double kSizeOfDiagonal = 0.1;

// SplitMix64: the same corrupted bytes on every platform and standard library.
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  uint64_t state_;
};

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One corrupted copy: its name (for the failure message) and bytes.
struct Variant {
  std::string name;
  std::string bytes;
};

std::vector<Variant> variantsOf(const std::string& original) {
  std::vector<Variant> out;
  for (int k = 1; k <= kTruncations; ++k) {
    const size_t at = original.size() * size_t(k) / size_t(kTruncations + 1);
    out.push_back({"truncated at byte " + std::to_string(at), original.substr(0, at)});
  }
  for (int seed = 0; seed < kFlipSets; ++seed) {
    Random random(uint64_t(seed) + 1);
    std::string b = original;
    for (int i = 0; i < kFlipsPerCopy; ++i) b[random.next() % b.size()] = char(random.next() & 0xFF);
    out.push_back({std::to_string(kFlipsPerCopy) + " bytes overwritten, seed " + std::to_string(seed + 1), b});
  }
  return out;
}

bool isCad(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".step" || e == ".stp" || e == ".iges" || e == ".igs" || e == ".brep" || e == ".brp";
}

std::vector<fs::path> cadFiles() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kFolder))
    if (e.is_regular_file() && isCad(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// What one run of a corrupted copy must end in.
void expectCleanOutcome(const fs::path& corrupt, const std::string& what, const ScratchDir& dir, double size) {
  const std::string out = dir.file("out.msh");
  fs::remove(out);
  const CliRun r = galm::testing::runGalm("mesh '" + corrupt.string() + "' -o '" + out + "' --size " +
                                          std::to_string(size) + " --elements-per-circle 0 -q",
                                          kTimeLimitSeconds);
  SCOPED_TRACE(corrupt.filename().string() + ", " + what);
  ASSERT_NE(r.code, galm::testing::kTimedOut) << "no answer within " << kTimeLimitSeconds << " s";
  ASSERT_TRUE(r.code == 0 || r.code == 3 || r.code == 4) << "exit " << r.code << " (a crash is 128 + signal)\n"
                                                         << r.output;
  if (r.code == 0) {
    const CliRun check = galm::testing::runGalm("check '" + out + "'");
    EXPECT_EQ(check.code, 0) << check.output;
    EXPECT_NE(check.output.find("verify: valid"), std::string::npos) << check.output;
    return;
  }
  EXPECT_FALSE(fs::exists(out)) << "a failed run left an output file";
  int errorLines = 0;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("galm: error: ", 0) != 0) continue;
    ++errorLines;
    EXPECT_NE(line.find(corrupt.string()), std::string::npos) << "the error does not name the file: " << line;
  }
  EXPECT_EQ(errorLines, 1) << r.output;
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_TRUE(e.path() == corrupt) << "left behind: " << e.path();
}

void fuzz(const fs::path& file) {
  const std::string original = readBytes(file);
  ASSERT_FALSE(original.empty()) << file;
  const double size = kSizeOfDiagonal * galm::model::Model::load(file.string()).boundingBox().diagonal();
  ScratchDir dir("galm_fuzz");
  for (const Variant& v : variantsOf(original)) {
    const fs::path corrupt = dir.path() / ("corrupt" + file.extension().string());
    std::ofstream(corrupt, std::ios::binary) << v.bytes;
    expectCleanOutcome(corrupt, v.name, dir, size);
    fs::remove(corrupt);
  }
}

}  // namespace

#ifdef GALM_FUZZ_EXTERNAL
TEST(CadFuzzExternal, EveryCorruptedExternalFileEndsInACleanErrorOrAValidMesh) {
  const std::vector<fs::path> files = cadFiles();
  ASSERT_GE(files.size(), 10u) << kFolder;
  for (const fs::path& f : files) fuzz(f);
}
#else
TEST(CadFuzz, SamplesCoverEveryReader) {
  std::set<std::string> kinds;
  for (const fs::path& f : cadFiles()) kinds.insert(f.extension().string());
  EXPECT_TRUE(kinds.count(".step") && kinds.count(".igs") && kinds.count(".brep")) << "samples/ lacks a format";
}

TEST(CadFuzz, EveryCorruptedSampleEndsInACleanErrorOrAValidMesh) {
  for (const fs::path& f : cadFiles()) fuzz(f);
}

// The input that found the reader crash: OCCT's STEP translator dereferenced a null
// direction (StepGeom_Direction::NbDirectionRatios) and the process died with SIGSEGV.
// The read now runs in a child process, and the crash is one input error.
TEST(CadFuzz, TheFlippedBracketThatCrashedOcctsStepReaderIsAnInputError) {
  const fs::path file = fs::path(GALM_SAMPLES_DIR) / "bracket.step";
  const Variant v = variantsOf(readBytes(file))[size_t(kTruncations)];  // the first flipped copy
  ScratchDir dir("galm_fuzz");
  const fs::path corrupt = dir.path() / "bracket_flipped.step";
  std::ofstream(corrupt, std::ios::binary) << v.bytes;
  const CliRun r = galm::testing::runGalm("mesh '" + corrupt.string() + "' -o '" + dir.file("out.msh") + "' -q",
                                          kTimeLimitSeconds);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("the CAD reader crashed on this file (SIGSEGV"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.file("out.msh")));
}
#endif

#ifndef GALM_FUZZ_EXTERNAL
// The input that found the reader hang: OCCT's BREP reader, given a stream that ends early,
// looped for ever on failed reads. The stream now throws on the first failed read.
TEST(CadFuzz, ATruncatedBrepIsAnInputErrorNotAnEndlessRead) {
  const fs::path file = fs::path(GALM_SAMPLES_DIR) / "washer.brep";
  const Variant v = variantsOf(readBytes(file))[0];  // the first truncation
  ScratchDir dir("galm_fuzz");
  const fs::path corrupt = dir.path() / "washer_truncated.brep";
  std::ofstream(corrupt, std::ios::binary) << v.bytes;
  const CliRun r = galm::testing::runGalm("mesh '" + corrupt.string() + "' -o '" + dir.file("out.msh") + "' -q",
                                          kTimeLimitSeconds);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("not a readable BREP file"), std::string::npos) << r.output;
}
#endif

#ifdef GALM_FUZZ_EXTERNAL
// The input that found the Gmsh abort: the ONERA M6 domain's IGES truncated at 5/7 of its
// length reads as a model whose face 9 Gmsh cannot mesh; Gmsh throws inside its OpenMP face
// loop, where the exception cannot be caught, and the process aborted. galm's terminate
// handler now reports it as a meshing failure of the file.
TEST(CadFuzzExternal, TheTruncatedM6DomainThatAbortedGmshIsAMeshingError) {
  const fs::path file = kFolder / "onera_m6_halfsphere_domain.igs";
  const Variant v = variantsOf(readBytes(file))[4];  // truncated at 5/7
  ScratchDir dir("galm_fuzz");
  const fs::path corrupt = dir.path() / "m6_truncated.igs";
  std::ofstream(corrupt, std::ios::binary) << v.bytes;
  const CliRun r = galm::testing::runGalm("mesh '" + corrupt.string() + "' -o '" + dir.file("out.msh") + "' -q",
                                          kTimeLimitSeconds);
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find(corrupt.string() + ": surface: Gmsh failed"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.file("out.msh")));
}
#endif
