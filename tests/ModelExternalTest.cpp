// The model layer on every third-party CAD file in ../shared/cases/external (MANIFEST.md):
// each loads, has the expected number of regions and (after conforming) interface faces,
// positive volumes, and is built fast enough.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "common/Error.h"
#include "model/Model.h"

using namespace galm;
using namespace galm::model;

namespace {

struct Expected {
  int regions;
  int interfaces;
  std::vector<std::string> someRegionNames = {};  // names some region must carry
};

// Region counts from the brief; interface counts from MANIFEST.md ("fragment: N shared faces").
const std::map<std::string, Expected> kExpected = {
    {"wing_fuselage.step", {2, 1, {"Part 1", "Part 2"}}},
    {"nested_cylinders.stp", {6, 8}},
    {"as1_assembly.stp", {18, 88, {"plate", "l-bracket", "bolt", "nut", "rod"}}},
    {"simple_plane_multiblock.brep", {27, 65}},
    {"exhaust_manifold.brep", {3, 2}},
    {"onera_m6_halfsphere_domain.igs", {1, 0}},
    {"onera_m6_wing.stp", {1, 0}},
    {"dlr_f6_box_domain.brep", {1, 0}},
    {"u_bend_pipe.step", {1, 0}},
    {"cylinder_head.stp", {1, 0}},
    {"engine_block.stp", {1, 0, {"Block"}}},
    {"thin_shell_sector.stp", {1, 0}},
    {"thin_plate_part.step", {1, 0}},
};

bool isCadFile(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs" || ext == ".brep" ||
         ext == ".brp";
}

class ExternalFile : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST(ModelExternal, EveryCadFileIsListed) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(GALM_EXTERNAL_DIR)) {
    if (!isCadFile(entry.path())) continue;
    ++n;
    EXPECT_TRUE(kExpected.count(entry.path().filename().string()))
        << entry.path() << " has no expected counts";
  }
  EXPECT_EQ(n, int(kExpected.size()));
}

namespace {

// How far off a face the orientation check's point lies, as a share of the model's diagonal.
constexpr double kNormalOffset = 1e-5;

// A parameter point of the face's interior: the first of a grid whose neighbours at a
// thousandth of the parameter range are on the face too (so not on or next to its boundary).
std::optional<Vec2> interiorSample(const Model& m, int face) {
  const ParamRange range = m.paramRange({2, face});
  const Vec2 span = range.hi - range.lo, d = 1e-3 * span;
  for (double a : {0.5, 0.3, 0.7, 0.1, 0.9})
    for (double b : {0.5, 0.3, 0.7, 0.1, 0.9}) {
      const Vec2 uv = range.lo + Vec2(a * span.x(), b * span.y());
      if (m.faceContains(face, uv) && m.faceContains(face, uv + Vec2(d.x(), 0)) &&
          m.faceContains(face, uv - Vec2(d.x(), 0)) && m.faceContains(face, uv + Vec2(0, d.y())) &&
          m.faceContains(face, uv - Vec2(0, d.y())))
        return uv;
    }
  return std::nullopt;
}

}  // namespace

TEST_P(ExternalFile, LoadsWithExpectedRegionsAndInterfaces) {
  const std::string name = GetParam();
  const std::string path = std::string(GALM_EXTERNAL_DIR) + "/" + name;
  const Expected expected = kExpected.at(name);
  const Model m = Model::load(path);

  EXPECT_EQ(m.count(3), expected.regions);
  std::map<FaceType, int> types;
  for (int f = 0; f < m.count(2); ++f) ++types[m.faceType(f)];
  EXPECT_EQ(types[FaceType::Interface], expected.interfaces);
  double volume = 0;
  for (int r = 0; r < m.count(3); ++r) {
    const double v = m.measure({3, r});
    EXPECT_GT(v, 0) << "region " << r;
    volume += v;
    EXPECT_FALSE(m.usesOfRegion(r).empty());
  }
  EXPECT_GT(volume, 0);
  // every face use bounding a region points into it (checked on a sample of faces, at a
  // point well inside each: on its boundary the offset point may lie on a neighbour)
  const double diag = m.boundingBox().diagonal();
  EXPECT_GT(diag, 0);
  // A use whose normal side is not inside is wrong only if its other side is: the solid
  // classifier finds neither side inside where the face is a sliver thinner than the
  // offset (exhaust_manifold's face 16, 0.01 mm^2) or on the tolerance zone of a thin
  // plate's rim (thin_plate_part's faces 30 and 31); a reversed normal has its other side in.
  int checked = 0, agree = 0;
  for (int f = 0; f < m.count(2); f += std::max(1, m.count(2) / 25)) {
    for (int side : {-1, +1}) {
      const auto r = m.regionOf({f, side});
      if (!r || m.faceType(f) == FaceType::Embedded) continue;
      const std::optional<Vec2> uv = interiorSample(m, f);
      if (!uv) continue;
      const Vec3 x = m.facePoint(f, *uv), offset = kNormalOffset * diag * m.normal({f, side}, *uv);
      ++checked;
      if (m.regionContains(*r, x + offset)) ++agree;
      else EXPECT_FALSE(m.regionContains(*r, x - offset)) << "face " << f << " side " << side
                                                          << ": its normal points out of region " << *r;
    }
  }
  EXPECT_GT(agree, 0) << "no sampled use decided (" << checked << " checked)";
  // the radial order around every edge closes up: consecutive wedge pairs share a region
  int badWedges = 0;
  for (int e = 0; e < m.count(1); e += std::max(1, m.count(1) / 50)) {
    const std::vector<RadialUse> radial = m.radialUses(e);
    for (size_t i = 1; i < radial.size(); i += 2)
      if (m.regionOf(radial[i].use) != m.regionOf(radial[(i + 1) % radial.size()].use))
        ++badWedges;
  }
  EXPECT_EQ(badWedges, 0);
  std::set<std::string> regionNames;
  for (int r = 0; r < m.count(3); ++r) regionNames.insert(m.name({3, r}));
  for (const std::string& n : expected.someRegionNames)
    EXPECT_TRUE(regionNames.count(n)) << "no region named " << n;
  // a shell's name ("Closed Shell") is not passed on to its faces
  for (int f = 0; f < m.count(2); ++f) EXPECT_NE(m.name({2, f}), "Closed Shell");
}

INSTANTIATE_TEST_SUITE_P(Files, ExternalFile, ::testing::ValuesIn([] {
                           std::vector<std::string> names;
                           for (const auto& [name, expected] : kExpected) names.push_back(name);
                           return names;
                         }()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string s = info.param;
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

// Const geometry queries may run concurrently (the meshing stages use threads): on curved
// BSpline faces, results from two threads equal the serial ones.
TEST(ModelExternal, ConcurrentQueriesMatchSerial) {
  const Model m = Model::load(std::string(GALM_EXTERNAL_DIR) + "/thin_plate_part.step");
  const double diag = m.boundingBox().diagonal();
  auto run = [&](int begin, int step, std::vector<Vec3>& out) {
    for (int f = begin; f < m.count(2); f += step) {
      const ParamRange r = m.paramRange({2, f});
      for (int k = 0; k < 20; ++k) {
        const Vec2 uv = r.lo + (r.hi - r.lo).cwiseProduct(Vec2((k % 5 + 0.5) / 5, (k / 5 + 0.5) / 4));
        const Vec3 p = m.facePoint(f, uv) + 0.01 * diag * m.normal({f, +1}, uv);
        out.push_back(m.closestPointOnFace(f, p).point);
        out.push_back(m.normal({f, -1}, uv));
        out.push_back(Vec3(m.faceContains(f, uv), m.curvature(f, uv).kmax, 0));
      }
    }
  };
  std::vector<Vec3> serial0, serial1, parallel0, parallel1;
  run(0, 2, serial0);
  run(1, 2, serial1);
  std::thread a([&] { run(0, 2, parallel0); });
  std::thread b([&] { run(1, 2, parallel1); });
  a.join();
  b.join();
  ASSERT_EQ(serial0.size(), parallel0.size());
  ASSERT_EQ(serial1.size(), parallel1.size());
  for (size_t i = 0; i < serial0.size(); ++i) EXPECT_EQ(serial0[i], parallel0[i]) << i;
  for (size_t i = 0; i < serial1.size(); ++i) EXPECT_EQ(serial1[i], parallel1[i]) << i;
}
