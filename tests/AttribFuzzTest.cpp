// Fuzz-style robustness of the attribute reader: truncated and mutated versions of the sample
// attribute files (deterministic pseudo-random byte flips, deletions, insertions and
// truncations) must give a valid result or a clean galm::Error, never a crash or a hang.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <random>
#include <sstream>

#include "attrib/AttributeSet.h"
#include "attrib/Report.h"
#include "common/Error.h"
#include "model/Construct.h"

using namespace galm;

namespace {

std::string readSample(const std::string& name) {
  std::ifstream in(std::string(GALM_SAMPLES_DIR) + "/" + name, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Outcome {
  int valid = 0;
  int errors = 0;
};

// One case: resolve, and on success also print the report (it evaluates every value again).
void runCase(const std::string& text, const model::Model& m, Outcome& out) {
  try {
    attrib::AttributeSet set = attrib::parseAttributes(text, "fuzz.yaml", m);
    EXPECT_FALSE(attrib::reportText(set, m).empty());
    ++out.valid;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input) << e.what();
    EXPECT_NE(std::string(e.what()).find("fuzz.yaml"), std::string::npos) << e.what();
    ++out.errors;
  }
  // Anything else escapes and fails the test.
}

void fuzz(const std::string& sample) {
  // A box as large as the bracket, so that selections by id and box find faces.
  model::Model m = model::makeBox(Vec3(-40, -40, -1), Vec3(60, 60, 60));
  const std::string text = readSample(sample);
  ASSERT_GT(text.size(), 200u) << sample;
  std::mt19937 rng(12345);  // fixed seed: the same cases every run
  const auto start = std::chrono::steady_clock::now();
  Outcome out;
  int cases = 0;
  // Truncation at every 7th byte.
  for (size_t n = 0; n < text.size(); n += 7, ++cases) runCase(text.substr(0, n), m, out);
  const std::string alphabet = "{}[]:,-#\"'\n \t!&*|>0123456789.exyzall";
  for (int i = 0; i < 300; ++i, ++cases) {
    std::string t = text;
    const int edits = 1 + int(rng() % 4);
    for (int k = 0; k < edits && !t.empty(); ++k) {
      size_t pos = rng() % t.size();
      switch (rng() % 4) {
        case 0: t[pos] = char(t[pos] ^ (1u << (rng() % 8))); break;      // bit flip
        case 1: t.erase(pos, 1 + rng() % 8); break;                        // deletion
        case 2: t.insert(pos, 1, alphabet[rng() % alphabet.size()]); break;  // insertion
        case 3: t[pos] = alphabet[rng() % alphabet.size()]; break;         // substitution
      }
    }
    runCase(t, m, out);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 60.0) << "too slow: a mutation may make the reader loop";
  // The mutations must exercise both paths.
  EXPECT_GT(out.valid, 0) << sample;
  EXPECT_GT(out.errors, 0) << sample;
  EXPECT_EQ(out.valid + out.errors, cases);
}

}  // namespace

TEST(AttribFuzz, BracketSample) { fuzz("bracket.yaml"); }
TEST(AttribFuzz, ExpressionSample) { fuzz("bracket_expressions.yaml"); }
