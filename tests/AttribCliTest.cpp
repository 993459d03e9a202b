// `galm attrib MODEL ATTRIB` through the executable: the resolved table of the bracket
// sample, JSON, located errors with exit code 3, and `galm mesh --attrib` progress.
#include <gtest/gtest.h>

#include "CliRun.h"

#include <array>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sys/wait.h>
#include "ScratchDir.h"

namespace {

using galm::testing::CliRun;

CliRun run(const std::string& args) { return galm::testing::runGalm(args); }

std::string samples(const std::string& name) { return std::string(GALM_SAMPLES_DIR) + "/" + name; }
std::string tmp(const std::string& name) { return galm::testing::scratch().file("attrib_cli_" + name); }

}  // namespace

TEST(AttribCli, BracketTable) {
  CliRun r = run("attrib " + samples("bracket.step") + " " + samples("bracket.yaml"));
  ASSERT_EQ(r.code, 0) << r.output;
  // Faces 0 and 1: `layers: none` by faces[1]; face 5 by faces[2] with its own values; the
  // rest by faces[0], whose ratio is solved from first 0.05, total 1, count 8.
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\n0 +-1 +0 +faces\[1\]:10 +none\n)"))) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\n5 +-1 +0 +faces\[2\]:12 +geometric +0\.02 +0\.519\d* +1\.2 +10\n)")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\n16 +-1 +0 +faces\[0\]:8 +geometric +0\.05 +1 +1\.25\d* +8\n)")))
      << r.output;
  EXPECT_NE(r.output.find("face uses with layers: 15"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("global size: 4"), std::string::npos);
  EXPECT_NE(r.output.find("edge 2: 1 (edges[0]:19)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("region 0: 4 elements (thickness[0]:27)"), std::string::npos) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\n5 +- +faces\[3\]:15 +3\n)"))) << r.output;
}

TEST(AttribCli, ExpressionsShowRanges) {
  CliRun r = run("attrib " + samples("bracket.step") + " " + samples("bracket_expressions.yaml"));
  ASSERT_EQ(r.code, 0) << r.output;
  // Face 3's count varies with y between 8 and 11: centroid value then [min..max].
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\n3 +-1 +0 +faces\[1\]:13 +geometric .* 9 \[8\.\.11\]\n)")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\n4 +-1 +0 +faces\[2\]:19 +adaptive )"))) << r.output;
}

TEST(AttribCli, Json) {
  CliRun r = run("attrib --json " + samples("bracket.step") + " " + samples("bracket.yaml"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("{\"face\": 5, \"side\": -1, \"region\": 0, \"rule\": 2, \"line\": 12, \"law\": \"geometric\", "
                          "\"first\": {\"centroid\": 0.02, \"min\": 0.02, \"max\": 0.02}"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("{\"region\": 0, \"elements\": 4, \"rule\": 0}"), std::string::npos) << r.output;
}

TEST(AttribCli, ErrorsAreLocatedWithExitCode3) {
  const std::string bad = tmp("bad.yaml");
  std::ofstream(bad) << "faces:\n  - select: all\n    layers: {first: 0.001, count: 0, ratio: 1.2}\n"
                        "  - select: 99\n    size: 1\n";
  CliRun r = run("attrib " + samples("bracket.step") + " " + bad);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find(bad + ":3:35: face 0: count must be at least 1, got 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(bad + ":4:13: no face 99 (the model has faces 0..16)"), std::string::npos) << r.output;
  // The mesh command validates the same way before meshing, and writes nothing.
  const std::string out = tmp("never.msh");
  std::remove(out.c_str());
  CliRun m = run("mesh " + samples("bracket.step") + " --attrib " + bad + " -o " + out);
  EXPECT_EQ(m.code, 3) << m.output;
  EXPECT_NE(m.output.find(bad + ":3:35:"), std::string::npos) << m.output;
  EXPECT_EQ(m.output.find("surface:"), std::string::npos) << m.output;
  EXPECT_FALSE(std::ifstream(out).good());
}

TEST(AttribCli, MissingAttributeFile) {
  CliRun r = run("attrib " + samples("bracket.step") + " " + tmp("missing.yaml"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find(tmp("missing.yaml") + ": attribute file not found"), std::string::npos) << r.output;
}

TEST(AttribCli, MeshReadsAttributes) {
  const std::string out = tmp("bracket.msh");
  CliRun r = run("mesh " + samples("bracket.step") + " --attrib " + samples("bracket.yaml") + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("attrib: 15 face uses with layers, 17 faces and 3 edges with sizes, 1 thickness "
                          "requests, global size 4"),
            std::string::npos)
      << r.output;
  // The file's global size reaches the surface mesher, and --size overrides it.
  auto triangles = [](const std::string& out) {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(out, m, std::regex(R"(surface: \d+ vertices, (\d+) triangles)"))) << out;
    return m.size() > 1 ? std::stoi(m[1]) : 0;
  };
  const std::string coarse = tmp("coarse.yaml");
  std::ofstream(coarse) << "size: 20   # coarse\n";
  CliRun c = run("mesh " + samples("bracket.step") + " --attrib " + coarse + " -o " + out);
  ASSERT_EQ(c.code, 0) << c.output;
  CliRun o = run("mesh " + samples("bracket.step") + " --attrib " + coarse + " --size 5 -o " + out);
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_GT(triangles(r.output), 2 * triangles(c.output));  // sizes 3 and 1 against 20
  EXPECT_GT(triangles(o.output), 3 * triangles(c.output) / 2);  // --size 5 against the file's 20
}
