// The command line on bad input: one clear line naming the file and the cause, the exit
// code of the error's kind, and no output file left behind.
#include <gtest/gtest.h>

#include "CliRun.h"
#include "model/Construct.h"
#include "model/Model.h"
#include "model/Scaled.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sys/wait.h>
#include "ScratchDir.h"

namespace fs = std::filesystem;

namespace {

using galm::testing::CliRun;

CliRun run(const std::string& args) { return galm::testing::runGalm(args); }

std::string tmp(const std::string& name) { return galm::testing::scratch().file("cli_" + name); }

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string sample() { return std::string(GALM_SAMPLES_DIR) + "/bracket.step"; }

// Runs `galm mesh input -o out` and checks: exit 3, the message names the input, nothing
// written at out.
void expectInputError(const std::string& input, const std::string& cause) {
  std::string out = tmp("out.msh");
  fs::remove(out);
  CliRun r = run("mesh '" + input + "' -o '" + out + "' -q");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find(input), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(cause), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  for (auto& e : fs::directory_iterator(galm::testing::scratch().path()))
    EXPECT_EQ(e.path().filename().string().find(".cli_out.tmp"), std::string::npos) << e.path();
}

}  // namespace

TEST(Cli, MissingFile) { expectInputError(tmp("does_not_exist.step"), "file not found"); }

TEST(Cli, EmptyFile) {
  write(tmp("empty.step"), "");
  expectInputError(tmp("empty.step"), "empty");
}

TEST(Cli, CorruptStep) {
  write(tmp("corrupt.step"), "this is not a STEP file\n\x01\x02\x03 garbage garbage\n");
  expectInputError(tmp("corrupt.step"), "STEP");
}

TEST(Cli, TruncatedStep) {
  std::ifstream in(sample(), std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(all.size(), 1000u);
  write(tmp("truncated.step"), all.substr(0, all.size() / 2));
  expectInputError(tmp("truncated.step"), "truncated");
}

TEST(Cli, UnknownExtension) {
  write(tmp("model.xyz"), "solid\n");
  expectInputError(tmp("model.xyz"), "extension");
}

TEST(Cli, NoClosedVolume) {
  expectInputError(std::string(GALM_SOURCE_DIR) + "/tests/data/open_face.step", "closed volume");
}

TEST(Cli, UsageErrorsExitWith2) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("mesh").code, 2);
  EXPECT_EQ(run("mesh " + sample() + " -o " + tmp("x.abc")).code, 2);
  EXPECT_EQ(run("mesh " + sample() + " -o " + tmp("x.msh") + " --size -1").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST(Cli, MeshThenCheckTheSample) {
  std::string out = tmp("bracket.msh"), report = tmp("bracket.json");
  fs::remove(out);
  CliRun r = run("mesh " + sample() + " -o " + out + " --report " + report);
  ASSERT_EQ(r.code, 0) << r.output;
  // One progress line per stage, each with its time.
  for (const char* stage : {"model:", "surface:", "volume:", "check:", "write:"})
    EXPECT_NE(r.output.find(stage), std::string::npos) << stage << "\n" << r.output;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_TRUE(fs::exists(report));
  CliRun c = run("check " + out + " --json");
  EXPECT_EQ(c.code, 0) << c.output;
  EXPECT_TRUE(std::regex_search(c.output, std::regex("\"inverted\":\\s*0[,\\s}]"))) << c.output;
  CliRun t = run("check " + out);
  EXPECT_EQ(t.code, 0) << t.output;
  EXPECT_NE(t.output.find("verify: valid"), std::string::npos) << t.output;
}

TEST(Cli, CheckOnAMissingMeshIsAnInputError) {
  CliRun r = run("check " + tmp("nothing.msh"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("nothing.msh"), std::string::npos) << r.output;
}

TEST(Cli, BracketLayersGrowWithStrictLayers) {
  // The bracket sample has convex and concave edges and faces without layers next to
  // layered ones: blends, transitions and layers ended at the unlayered faces. With
  // --strict-layers any layer failure would stop with exit 4; it must mesh.
  std::string out = tmp("strict.msh");
  fs::remove(out);
  std::string attrib = std::string(GALM_SAMPLES_DIR) + "/bracket.yaml";
  CliRun strict = run("mesh " + sample() + " --attrib " + attrib + " --strict-layers -o " + out);
  EXPECT_EQ(strict.code, 0) << strict.output;
  EXPECT_EQ(strict.output.find("meshing without layers"), std::string::npos) << strict.output;
  EXPECT_TRUE(fs::exists(out));
  CliRun check = run("check " + out);
  EXPECT_EQ(check.code, 0) << check.output;
}

// `galm mesh --attrib` with layers that can be grown (the sphere of a sphere in a box): the
// layer summary on stdout, the "layers" key in the report, the layer data in the MSH file;
// -q prints nothing.
TEST(Cli, MeshWithLayersPrintsAndWritesTheLayerReport) {
  galm::model::Model m = galm::model::makeSphereInBox(1.0, 3.0);
  const std::string model = tmp("sphere_in_box.brep"), attrib = tmp("sphere_layers.yaml");
  galm::model::writeBrep(m, model);
  write(attrib,
        "faces:\n"
        "  - select: {inside: [-1.01, -1.01, -1.01, 1.01, 1.01, 1.01]}\n"
        "    layers: {first: 0.01, ratio: 1.2, count: 5}\n");
  const std::string out = tmp("sphere_layers.msh"), report = tmp("sphere_layers.json");
  fs::remove(out);
  fs::remove(report);
  CliRun r = run("mesh " + model + " --attrib " + attrib + " --size 0.3 --strict-layers -o " +
                 out + " --report " + report);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("layers: 1 layered face use, "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("first within 20.0%"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("of the request: 100.0%"), std::string::npos) << r.output;
  std::ifstream in(report);
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"layers\": {"), std::string::npos) << json;
  EXPECT_NE(json.find("\"firstHeightShare\": 1.0"), std::string::npos) << json;
  EXPECT_NE(json.find("\"counts\""), std::string::npos) << json;  // the quality report stays
  std::ifstream mesh(out);
  std::string msh((std::istreambuf_iterator<char>(mesh)), std::istreambuf_iterator<char>());
  EXPECT_NE(msh.find("$ElementData\n1\n\"layer\""), std::string::npos);

  CliRun quiet = run("mesh " + model + " --attrib " + attrib + " --size 0.3 -q -o " + out);
  ASSERT_EQ(quiet.code, 0) << quiet.output;
  EXPECT_EQ(quiet.output, "");
}

namespace {

// A washer 1 thick (a ring of radii 10 and 30), written as STEP for the thin-section tests.
std::string washer() {
  std::string path = tmp("washer.step");
  if (!fs::exists(path)) galm::model::writeStep(galm::model::makeRing(10, 30, 1), path);
  return path;
}

}  // namespace

TEST(Cli, ThickenAMeshGivesFourThroughAndReportsIt) {
  std::string mesh = tmp("washer.msh"), out = tmp("washer4.msh"), report = tmp("washer4.json");
  fs::remove(out);
  fs::remove(report);
  CliRun m = run("mesh " + washer() + " --size 3 -o " + mesh + " -q");
  ASSERT_EQ(m.code, 0) << m.output;
  CliRun t = run("thicken " + mesh + " --model " + washer() + " --through 4 -o " + out +
                 " --report " + report);
  ASSERT_EQ(t.code, 0) << t.output;
  EXPECT_NE(t.output.find("after:"), std::string::npos) << t.output;
  EXPECT_TRUE(std::regex_search(t.output, std::regex("after: [0-9]+ tets; [0-9]+ of [0-9]+ boundary "
                                                     "vertices with an opposite vertex, 0 deficient paths, "
                                                     "fewest edges through 4")))
      << t.output;
  EXPECT_TRUE(fs::exists(report));
  CliRun c = run("check " + out);
  EXPECT_EQ(c.code, 0) << c.output;
}

TEST(Cli, ThickenRefusesAMeshOfAnotherModel) {
  std::string mesh = tmp("washer.msh"), out = tmp("wrong.msh");
  fs::remove(out);
  ASSERT_EQ(run("mesh " + washer() + " --size 3 -o " + mesh + " -q").code, 0);
  std::string box = tmp("unit_box.step");
  galm::model::writeStep(galm::model::makeBox(galm::Vec3(0, 0, 0), galm::Vec3(1, 1, 1)), box);
  CliRun t = run("thicken " + mesh + " --model " + box + " --through 4 -o " + out);
  EXPECT_EQ(t.code, 3) << t.output;
  EXPECT_NE(t.output.find("was the mesh made from this model"), std::string::npos) << t.output;
  EXPECT_FALSE(fs::exists(out));
}

// Without --model, thicken uses the model that galm mesh recorded in the file; a model
// that is gone, or a file that records none, is a clear error with no output.
TEST(Cli, ThickenFindsTheModelTheMeshRecords) {
  const std::string model = tmp("moved_washer.step"), mesh = tmp("moved_washer.msh"),
                    out = tmp("moved_washer4.msh");
  fs::copy_file(washer(), model, fs::copy_options::overwrite_existing);
  fs::remove(out);
  ASSERT_EQ(run("mesh " + model + " --size 3 -o " + mesh + " -q").code, 0);
  CliRun t = run("thicken " + mesh + " --through 4 -o " + out + " -q");
  ASSERT_EQ(t.code, 0) << t.output;
  EXPECT_TRUE(fs::exists(out));
  // The refined mesh records the model too, and Gmsh's own reader takes the file.
  CliRun again = run("thicken " + out + " --through 4 -o " + tmp("moved_washer4b.msh") + " -q");
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(run("check " + out).code, 0);
  fs::remove(out);
  fs::remove(model);
  CliRun gone = run("thicken " + mesh + " --through 4 -o " + out);
  EXPECT_EQ(gone.code, 3) << gone.output;
  EXPECT_NE(gone.output.find("which is not there any more: pass --model"), std::string::npos)
      << gone.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, MeshWithAThicknessRequestRefinesAfterTheFill) {
  std::string yaml = tmp("washer.yaml"), out = tmp("washer_req.msh"), report = tmp("washer_req.json");
  {
    std::ofstream f(yaml);
    f << "thickness:\n  - select: all\n    elements: 3\n";
  }
  CliRun m = run("mesh " + washer() + " --size 3 --attrib " + yaml + " -o " + out + " --report " + report);
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_NE(m.output.find("thickness (3 through)"), std::string::npos) << m.output;
  std::ifstream in(report);
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(std::regex_search(json, std::regex("\"deficientPaths\":\\s*0"))) << json.substr(0, 400);
}

// A layer stage that fails is exit 4 with the face named and no output by default; with
// --allow-no-layers the mesh is written without layers and the report says why.
TEST(Cli, FailedLayersAreAnErrorUnlessAllowed) {
  galm::model::Model m = galm::model::makeCubeInBox(1.0, 3.0);
  const std::string model = tmp("failing_layers.brep"), attrib = tmp("failing_layers.yaml");
  galm::model::writeBrep(m, model);
  int side = -1;
  for (int f = 0; f < m.count(2); ++f)
    if (std::abs(m.centroid(galm::EntityId{2, f}).x() - 1.0) < 1e-9) side = f;
  ASSERT_GE(side, 0);
  // The count falls below one inside the face, not at its corners and centroid.
  write(attrib, "faces:\n  - select: " + std::to_string(side) +
                    "\n    layers: {first: 0.01, ratio: 1.2, count: \"1 - 100*y^2*(y^2-1)^2\"}\n");
  const std::string out = tmp("failing_layers.msh"), report = tmp("failing_layers.json");
  fs::remove(out);
  fs::remove(report);
  CliRun strict = run("mesh " + model + " --attrib " + attrib + " --size 0.3 -o " + out +
                      " --report " + report);
  EXPECT_EQ(strict.code, 4) << strict.output;
  EXPECT_NE(strict.output.find("model face " + std::to_string(side)), std::string::npos)
      << strict.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(report));
  CliRun allowed = run("mesh " + model + " --attrib " + attrib + " --size 0.3 --allow-no-layers -o " +
                       out + " --report " + report);
  ASSERT_EQ(allowed.code, 0) << allowed.output;
  EXPECT_NE(allowed.output.find("meshing without layers"), std::string::npos) << allowed.output;
  std::ifstream in(report);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"status\": \"failed\""), std::string::npos) << json;
  EXPECT_NE(json.find("model face " + std::to_string(side)), std::string::npos) << json;
}

// The fill's refinement beside the layers from the command line: a slab 0.02 thick with
// layers on its bottom at size 0.25 is meshed again finer and the report says so
// (layers.fillRefinement); --fill-slab-aspect 0 turns it off and the report has none.
TEST(Cli, ThinSlabWithLayersIsRefinedForTheFillUnlessTurnedOff) {
  const galm::model::Model m = galm::model::makeBox(galm::Vec3(0, 0, 0), galm::Vec3(1, 1, 0.02));
  const std::string model = tmp("thin_slab.brep"), attrib = tmp("thin_slab.yaml");
  galm::model::writeBrep(m, model);
  int bottom = -1;
  for (int f = 0; f < m.count(2); ++f)
    if (std::abs(m.centroid(galm::EntityId{2, f}).z()) < 1e-9) bottom = f;
  ASSERT_GE(bottom, 0);
  write(attrib, "faces:\n  - select: " + std::to_string(bottom) +
                    "\n    layers: {first: 0.001, ratio: 1.2, count: 5}\n");
  const std::string out = tmp("thin_slab.msh"), report = tmp("thin_slab.json");
  auto refinedVertices = [&](const std::string& extra) {
    CliRun r = run("mesh " + model + " --attrib " + attrib + " --size 0.25 -o " + out +
                   " --report " + report + extra);
    EXPECT_EQ(r.code, 0) << r.output;
    std::ifstream in(report);
    const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = json.find("\"fillRefinement\"");
    EXPECT_NE(at, std::string::npos) << json;
    const size_t n = json.find("\"wallVertices\":", at);
    return n == std::string::npos ? -1 : std::atoi(json.c_str() + n + 15);
  };
  EXPECT_GT(refinedVertices(""), 0);
  EXPECT_EQ(refinedVertices(" --fill-slab-aspect 0"), 0);
}

// `--elements hybrid` on the bracket sample with its layers: the stage line, the report's
// "hybrid" counts matching the MSH file's prisms and pyramids (as `galm check` reads them
// back), and the same mesh written as SU2. A value other than tets or hybrid is a usage error.
TEST(Cli, HybridLayersAreWrittenAsPrismsAndPyramids) {
  const std::string attrib = std::string(GALM_SAMPLES_DIR) + "/bracket.yaml";
  const std::string out = tmp("hybrid.msh"), report = tmp("hybrid.json"), su2 = tmp("hybrid.su2");
  EXPECT_EQ(run("mesh " + sample() + " --attrib " + attrib + " --elements prisms -o " + out).code, 2);
  CliRun r = run("mesh " + sample() + " --attrib " + attrib + " --elements hybrid -o " + out + " --report " + report);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("hybrid: "), std::string::npos) << r.output;
  std::ifstream in(report);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::smatch prisms, pyramids;
  ASSERT_TRUE(std::regex_search(json, prisms, std::regex("\"prisms\":\\s*([0-9]+)"))) << json;
  ASSERT_TRUE(std::regex_search(json, pyramids, std::regex("\"pyramids\":\\s*([0-9]+)"))) << json;
  EXPECT_GT(std::stoi(prisms[1]), 0);
  CliRun c = run("check " + out + " --json");
  ASSERT_EQ(c.code, 0) << c.output;
  EXPECT_TRUE(std::regex_search(c.output, std::regex("\"prism\":\\s*" + prisms[1].str() + "[,\\s}]"))) << c.output;
  EXPECT_TRUE(std::regex_search(c.output, std::regex("\"pyramid\":\\s*" + pyramids[1].str() + "[,\\s}]")))
      << c.output;
  EXPECT_TRUE(std::regex_search(c.output, std::regex("\"inverted\":\\s*0[,\\s}]"))) << c.output;
  CliRun s = run("mesh " + sample() + " --attrib " + attrib + " --elements hybrid -q -o " + su2);
  ASSERT_EQ(s.code, 0) << s.output;
  std::ifstream f(su2);
  std::string first, second;
  std::getline(f, first);
  std::getline(f, second);
  EXPECT_EQ(second, "NDIME= 3");
}

namespace {

// The "counts" object of `galm check --json` on a mesh file.
std::string countsOf(const std::string& mesh) {
  CliRun c = run("check " + mesh + " --json");
  EXPECT_EQ(c.code, 0) << c.output;
  std::smatch m;
  return std::regex_search(c.output, m, std::regex("\"counts\":\\s*\\{[^}]*\\}")) ? m.str() : c.output;
}

}  // namespace

// The bracket drawn 1024 times smaller meshes by default, and with --scale-invariant,
// exactly as the part at its own size, count for count, because Gmsh and TetGen get both in
// one canonical frame (README, Units); --no-scale-invariant hands Gmsh the part at its own
// scale, where Gmsh's absolute constants give another mesh (4624 vertices against 4554 at
// the part's own size, ScaleInvarianceTest), still a valid one.
TEST(Cli, ScaleInvarianceIsTheDefaultAndCanBeTurnedOff) {
  const std::string unit = tmp("bracket_1.brep"), small = tmp("bracket_2m10.brep"), ref = tmp("scale_ref.msh"),
                    inv = tmp("scale_inv.msh"), off = tmp("scale_off.msh");
  // Both through the same reader: the part as read from the sample, and 1024 times smaller.
  const galm::model::Model part = galm::model::Model::load(sample());
  galm::model::writeBrep(part, unit);
  galm::model::writeBrep(galm::model::scaledModel(part, 1.0 / 1024), small);
  ASSERT_EQ(run("mesh " + unit + " -o " + ref + " -q").code, 0);
  for (const std::string flag : {"", " --scale-invariant"}) {
    CliRun on = run("mesh " + small + flag + " -o " + inv + " -q");
    ASSERT_EQ(on.code, 0) << on.output;
    EXPECT_EQ(countsOf(inv), countsOf(ref)) << flag;
  }
  CliRun o = run("mesh " + small + " --no-scale-invariant -o " + off + " -q");
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_NE(countsOf(off), countsOf(ref));
  EXPECT_NE(run("check " + off).output.find("verify: valid"), std::string::npos);
}
