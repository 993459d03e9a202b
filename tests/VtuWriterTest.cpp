#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/Error.h"
#include "common/Predicates.h"
#include "io/VtuWriter.h"
#include "mesh/Mesh.h"
#include "ScratchDir.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;
namespace fs = std::filesystem;

namespace {

// A fresh, empty folder for this test under the build tree.
fs::path testDir(const std::string& name) {
  const fs::path dir = galm::testing::scratch().path() / "io_tests" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The integer value of attribute `name` in the first tag that has it.
long attribute(const std::string& xml, const std::string& name) {
  const std::string key = name + "=\"";
  const size_t at = xml.find(key);
  if (at == std::string::npos) return -1;
  return std::stol(xml.substr(at + key.size()));
}

// The values of the DataArray whose opening tag starts at `tag`, as text words: the body of
// an ASCII array, or an appended raw array decoded by its type and UInt64 byte count.
std::vector<std::string> arrayWords(const std::string& xml, size_t tag) {
  const size_t close = xml.find('>', tag);
  const std::string head = xml.substr(tag, close - tag);
  std::vector<std::string> out;
  if (head.find("format=\"appended\"") == std::string::npos) {
    const size_t end = xml.find("</DataArray>", close);
    std::istringstream in(xml.substr(close + 1, end - close - 1));
    for (std::string w; in >> w;) out.push_back(w);
    return out;
  }
  const size_t at = head.find("offset=\"");
  const size_t offset = std::stoul(head.substr(at + 8));
  const size_t data = xml.find('_', xml.find("<AppendedData encoding=\"raw\">")) + 1 + offset;
  uint64_t bytes = 0;
  std::memcpy(&bytes, xml.data() + data, sizeof bytes);
  const char* p = xml.data() + data + sizeof bytes;
  auto decode = [&](auto zero) {
    using T = decltype(zero);
    for (size_t i = 0; i < bytes / sizeof(T); ++i) {
      T v;
      std::memcpy(&v, p + i * sizeof(T), sizeof(T));
      std::ostringstream w;
      w.precision(17);
      w << +v;
      out.push_back(w.str());
    }
  };
  if (head.find("\"Float64\"") != std::string::npos) decode(double{});
  else if (head.find("\"Int64\"") != std::string::npos) decode(int64_t{});
  else if (head.find("\"Int32\"") != std::string::npos) decode(int32_t{});
  else if (head.find("\"UInt8\"") != std::string::npos) decode(uint8_t{});
  return out;
}

// The values of the DataArray called `name`, as text words.
std::vector<std::string> words(const std::string& xml, const std::string& name) {
  const size_t named = xml.find("Name=\"" + name + "\"");
  if (named == std::string::npos) return {};
  return arrayWords(xml, xml.rfind("<DataArray", named));
}

std::vector<long> ints(const std::string& xml, const std::string& name) {
  std::vector<long> out;
  for (const auto& w : words(xml, name)) out.push_back(std::stol(w));
  return out;
}

// The Points DataArray has no Name: its values, as doubles.
std::vector<double> points(const std::string& xml) {
  std::vector<double> out;
  for (const auto& w : arrayWords(xml, xml.find("<DataArray", xml.find("<Points>")))) out.push_back(std::stod(w));
  return out;
}

// Two tets (regions 0 and 1) sharing a face; the six boundary triangles on faces 0 (three
// of the first tet) and 1 (three of the second); the shared triangle stays on region 0.
// An isolated vertex is created and deleted first so that the point numbering must skip
// a dead slot.
mesh::Mesh twoTets() {
  mesh::Mesh m;
  const Entity dead = m.createVertex(Vec3(9, 9, 9), EntityId{3, 0});
  std::vector<Entity> v;
  for (Vec3 p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)})
    v.push_back(m.createVertex(p, EntityId{3, 0}));
  m.destroy(dead);
  const Entity t0[4] = {v[0], v[1], v[2], v[3]};
  const Entity t1[4] = {v[1], v[2], v[3], v[4]};
  m.buildEntity(Topo::Tet, EntityId{3, 0}, t0);
  m.buildEntity(Topo::Tet, EntityId{3, 1}, t1);
  const int faces[6][4] = {{0, 1, 2, 0}, {0, 1, 3, 0}, {0, 2, 3, 0},
                           {1, 2, 4, 1}, {1, 3, 4, 1}, {2, 3, 4, 1}};
  for (const auto& f : faces) {
    const Entity tri[3] = {v[f[0]], v[f[1]], v[f[2]]};
    const Entity e = m.findEntity(Topo::Triangle, tri);
    EXPECT_TRUE(e.valid());
    m.reclassify(e, EntityId{2, f[3]});
  }
  return m;
}

// Signed volume of VTK cell `cell` by VTK's own wedge triangulation (vtkWedge::Triangulate:
// {0,2,1,3}, {1,3,5,4}, {1,2,5,3}) or as a tet, read back from the file's arrays.
double vtkVolume(const std::vector<double>& xyz, const std::vector<long>& conn, long first,
                 long type) {
  auto p = [&](long k) {
    const long id = conn[first + k];
    return Vec3(xyz[3 * id], xyz[3 * id + 1], xyz[3 * id + 2]);
  };
  if (type == 10) return tetVolume(p(0), p(1), p(2), p(3));
  if (type == 13)
    return tetVolume(p(0), p(2), p(1), p(3)) + tetVolume(p(1), p(3), p(5), p(4)) +
           tetVolume(p(1), p(2), p(5), p(3));
  if (type == 14)  // vtkPyramid: base (0,1,2,3) normal toward the apex 4
    return tetVolume(p(0), p(1), p(2), p(4)) + tetVolume(p(0), p(2), p(3), p(4));
  return 0;
}

}  // namespace

// Both encodings, each read back by its own rules: the same arrays.
TEST(VtuWriter, TwoTetsWithBoundaryInBothEncodings) {
  for (io::VtuEncoding encoding : {io::VtuEncoding::Binary, io::VtuEncoding::Ascii}) {
  const bool binary = encoding == io::VtuEncoding::Binary;
  SCOPED_TRACE(binary ? "binary" : "ascii");
  const fs::path file = testDir("two_tets") / "mesh.vtu";
  io::writeVtu(twoTets(), file.string(), {}, {}, encoding);
  ASSERT_TRUE(fs::exists(file));
  const std::string xml = readFile(file);

  EXPECT_NE(xml.find(std::string("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                                 "byte_order=\"LittleEndian\"") +
                     (binary ? " header_type=\"UInt64\">" : ">")),
            std::string::npos);
  EXPECT_EQ(xml.find("<AppendedData encoding=\"raw\">") != std::string::npos, binary);
  EXPECT_EQ(xml.find("format=\"ascii\"") != std::string::npos, !binary);
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), 5);
  EXPECT_EQ(attribute(xml, "NumberOfCells"), 8);  // 2 tets + 6 boundary triangles

  EXPECT_EQ(ints(xml, "types"), (std::vector<long>{10, 10, 5, 5, 5, 5, 5, 5}));
  EXPECT_EQ(ints(xml, "offsets"), (std::vector<long>{4, 8, 11, 14, 17, 20, 23, 26}));
  EXPECT_EQ(ints(xml, "region"), (std::vector<long>{0, 1, -1, -1, -1, -1, -1, -1}));
  EXPECT_EQ(ints(xml, "dim"), (std::vector<long>{3, 3, 2, 2, 2, 2, 2, 2}));
  std::vector<long> face = ints(xml, "face");
  ASSERT_EQ(face.size(), 8u);
  EXPECT_EQ(face[0], -1);
  EXPECT_EQ(face[1], -1);
  EXPECT_EQ(std::count(face.begin(), face.end(), 0), 3);
  EXPECT_EQ(std::count(face.begin(), face.end(), 1), 3);

  // Points are the live vertices in index order (the dead one skipped), and the tets
  // reference them compactly and keep their positive orientation.
  const std::vector<double> xyz = points(xml);
  EXPECT_EQ(xyz, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1}));
  const std::vector<long> conn = ints(xml, "connectivity");
  ASSERT_EQ(conn.size(), 26u);
  EXPECT_EQ(std::vector<long>(conn.begin(), conn.begin() + 8),
            (std::vector<long>{0, 1, 2, 3, 1, 2, 3, 4}));
  for (long id : conn) EXPECT_TRUE(id >= 0 && id < 5) << id;
  EXPECT_GT(vtkVolume(xyz, conn, 0, 10), 0);
  EXPECT_GT(vtkVolume(xyz, conn, 4, 10), 0);
  }
}

TEST(VtuWriter, FullPrecisionCoordinatesInBothEncodings) {
  for (io::VtuEncoding encoding : {io::VtuEncoding::Binary, io::VtuEncoding::Ascii}) {
  mesh::Mesh m;
  m.createVertex(Vec3(0.1, 1.0 / 3.0, -2e-300), EntityId{0, 0});
  const fs::path file = testDir("precision") / "p.vtu";
  io::writeVtu(m, file.string(), {}, {}, encoding);
  const std::string xml = readFile(file);
  // Text has each coordinate's shortest form that reads back exactly.
  if (encoding == io::VtuEncoding::Ascii) {
    EXPECT_NE(xml.find("0.1 0.3333333333333333 -2e-300"), std::string::npos);
  }
  const std::vector<double> xyz = points(xml);
  ASSERT_EQ(xyz.size(), 3u);
  EXPECT_EQ(xyz[0], 0.1);  // exact round trip
  EXPECT_EQ(xyz[1], 1.0 / 3.0);
  EXPECT_EQ(xyz[2], -2e-300);
  EXPECT_EQ(attribute(xml, "NumberOfCells"), 0);  // a vertex alone is no cell
  }
}

TEST(VtuWriter, PrismAndPyramidArePositiveInVtkOrder) {
  mesh::Mesh m;
  std::vector<Entity> p, y;
  for (Vec3 x : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 0, 1),
                 Vec3(0, 1, 1)})
    p.push_back(m.createVertex(x, EntityId{3, 2}));
  m.buildEntity(Topo::Prism, EntityId{3, 2}, p);
  for (Vec3 x : {Vec3(3, 0, 0), Vec3(4, 0, 0), Vec3(4, 1, 0), Vec3(3, 1, 0), Vec3(3.5, 0.5, 1)})
    y.push_back(m.createVertex(x, EntityId{3, 5}));
  m.buildEntity(Topo::Pyramid, EntityId{3, 5}, y);
  const fs::path file = testDir("hybrid") / "h.vtu";
  io::writeVtu(m, file.string());
  const std::string xml = readFile(file);
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), 11);
  EXPECT_EQ(attribute(xml, "NumberOfCells"), 2);
  EXPECT_EQ(ints(xml, "types"), (std::vector<long>{13, 14}));
  EXPECT_EQ(ints(xml, "region"), (std::vector<long>{2, 5}));
  const std::vector<long> conn = ints(xml, "connectivity");
  // galm prism (0,1,2,3,4,5) -> VTK wedge (0,2,1,3,5,4); pyramid unchanged.
  EXPECT_EQ(conn, (std::vector<long>{0, 2, 1, 3, 5, 4, 6, 7, 8, 9, 10}));
  const std::vector<double> xyz = points(xml);
  EXPECT_NEAR(vtkVolume(xyz, conn, 0, 13), 0.5, 1e-15);
  EXPECT_NEAR(vtkVolume(xyz, conn, 6, 14), 1.0 / 3.0, 1e-15);
}

TEST(VtuWriter, EmptyMesh) {
  const fs::path file = testDir("empty") / "e.vtu";
  io::writeVtu(mesh::Mesh(), file.string());
  const std::string xml = readFile(file);
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), 0);
  EXPECT_EQ(attribute(xml, "NumberOfCells"), 0);
  EXPECT_NE(xml.find("</VTKFile>"), std::string::npos);
}

TEST(VtuWriter, ReplacesTargetAndLeavesNoTemporary) {
  const fs::path dir = testDir("replace");
  const fs::path file = dir / "m.vtu";
  { std::ofstream(file) << "old"; }
  io::writeVtu(twoTets(), file.string());
  EXPECT_EQ(attribute(readFile(file), "NumberOfCells"), 8);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "m.vtu");
  }
  EXPECT_EQ(entries, 1);
}

TEST(VtuWriter, MissingFolderThrowsAndWritesNothing) {
  const fs::path dir = testDir("missing") / "no-such-folder";
  const fs::path file = dir / "m.vtu";
  try {
    io::writeVtu(twoTets(), file.string());
    FAIL() << "writing into a missing folder did not throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_TRUE(fs::is_empty(dir.parent_path()));
}

TEST(VtuWriter, LayerIndexAsCellData) {
  const fs::path file = testDir("layers") / "m.vtu";
  mesh::Mesh m = twoTets();
  io::writeVtu(m, file.string());
  EXPECT_EQ(readFile(file).find("Name=\"layer\""), std::string::npos);  // only when given
  io::writeVtu(m, file.string(), std::vector<int>{0, -1});
  EXPECT_EQ(ints(readFile(file), "layer"), (std::vector<long>{0, -1, -1, -1, -1, -1, -1, -1}));
}
