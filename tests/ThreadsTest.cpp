// Threads never change the mesh: galm's parallel chunks have bounds that depend only on the
// problem size, and their results are joined in chunk order (common/Parallel.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "CliRun.h"
#include "common/Parallel.h"
#include "ScratchDir.h"

using namespace galm;
namespace fs = std::filesystem;

namespace {

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh folder of this test's own (tests may run side by side).
fs::path freshDir(const std::string& name) {
  const fs::path dir = galm::testing::scratch().path() / "threads_tests" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST(Parallel, ChunksCoverEveryIndexOnceWhateverTheThreadCount) {
  for (int threads : {1, 2, 4}) {
    setThreadCount(threads);
    std::vector<std::atomic<int>> seen(100003);
    parallelChunks(seen.size(), 1000, [&](size_t begin, size_t end) {
      EXPECT_EQ(begin % 1000, 0u);  // the bounds depend on the size and grain alone
      EXPECT_EQ(end, std::min(seen.size(), begin + 1000));
      for (size_t i = begin; i < end; ++i) ++seen[i];
    });
    for (const auto& s : seen) ASSERT_EQ(s.load(), 1) << threads << " threads";
  }
  setThreadCount(0);
}

TEST(Parallel, SelectGivesTheKeptIndicesInOrderWhateverTheThreadCount) {
  std::mt19937 random(11);
  std::vector<char> flag(250001);
  for (char& f : flag) f = random() % 3 == 0;
  std::vector<uint32_t> expected;
  for (size_t i = 0; i < flag.size(); ++i)
    if (flag[i]) expected.push_back(uint32_t(i));
  for (int threads : {1, 2, 4}) {
    setThreadCount(threads);
    for (size_t grain : {size_t(1000), size_t(1) << 16, flag.size() + 5})
      EXPECT_EQ(parallelSelect<uint32_t>(flag.size(), grain, [&](size_t i) { return flag[i] != 0; }), expected)
          << threads << " threads, grain " << grain;
  }
  EXPECT_TRUE(parallelSelect<uint32_t>(0, 10, [](size_t) { return true; }).empty());
  setThreadCount(0);
}

// Equal keys with different payloads: the order among them is the same for 1, 2 and 4
// threads (std::sort alone is not stable, so this is what the fixed chunk bounds buy).
TEST(Parallel, SortGivesTheSameOrderOfEqualKeysWhateverTheThreadCount) {
  std::mt19937 random(7);
  std::vector<std::pair<int, int>> input(300000);
  for (size_t i = 0; i < input.size(); ++i) input[i] = {int(random() % 1000), int(i)};
  const auto byKey = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::vector<std::vector<std::pair<int, int>>> results;
  for (int threads : {1, 2, 4}) {
    setThreadCount(threads);
    std::vector<std::pair<int, int>> v = input;
    parallelSort(v, byKey);
    EXPECT_TRUE(std::is_sorted(v.begin(), v.end(), byKey));
    results.push_back(v);
  }
  setThreadCount(0);
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
}

// The bracket sample with its layers, as tets (MSH, whose writer runs in parallel) and as
// hybrid cells (VTU): the same bytes with 1, 2 and 4 threads.
TEST(Threads, LayeredRunsWriteTheSameBytesWithOneTwoAndFourThreads) {
  const fs::path dir = freshDir("bytes");
  const std::string model = std::string(GALM_SAMPLES_DIR) + "/bracket.step";
  const std::string attrib = std::string(GALM_SAMPLES_DIR) + "/bracket.yaml";
  for (const auto& [elements, ext] : {std::pair<std::string, std::string>{"tets", "msh"}, {"hybrid", "vtu"}}) {
      std::vector<std::string> bytes;
      for (int threads : {1, 2, 4}) {
        const fs::path out = dir / (elements + "_" + std::to_string(threads) + "." + ext);
        const galm::testing::CliRun r = galm::testing::runGalm("mesh " + model + " --attrib " + attrib + " --elements " +
                                                   elements + " --threads " + std::to_string(threads) +
                                                   " -q -o " + out.string());
        ASSERT_EQ(r.code, 0) << r.output;
        bytes.push_back(readBytes(out));
        ASSERT_GT(bytes.back().size(), 1000u);
      }
      EXPECT_EQ(bytes[0], bytes[1]) << elements << " " << ext << ": 1 and 2 threads differ";
      EXPECT_EQ(bytes[0], bytes[2]) << elements << " " << ext << ": 1 and 4 threads differ";
  }
}
