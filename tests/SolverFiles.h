#pragma once
// Readers of the solver formats for the tests, written after the formats' documentation
// and independent of galm's writers: SU2 native, and OpenFOAM's polyMesh (its cells'
// volumes as a finite-volume code takes them). CgnsFile.h reads CGNS through libcgns.
#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "common/Predicates.h"
#include "common/Vec.h"
#include "mesh/Topology.h"

namespace galm::testing {

namespace fs = std::filesystem;

struct Su2File {
  int dim = 0;
  std::vector<std::vector<long>> elements;  // type, nodes...
  std::vector<Vec3> points;
  std::map<std::string, std::vector<std::vector<long>>> markers;
};

// A reader after SU2's documentation of the native format: "KEY= value" lines, then the
// rows they announce.
inline Su2File readSu2(const fs::path& path) {
  std::ifstream in(path);
  Su2File f;
  std::string line;
  auto value = [](const std::string& l) { return l.substr(l.find('=') + 1); };
  auto row = [](const std::string& l) {
    std::istringstream s(l);
    std::vector<long> v;
    for (long x; s >> x;) v.push_back(x);
    return v;
  };
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '%') continue;
    if (line.rfind("NDIME=", 0) == 0) f.dim = std::stoi(value(line));
    if (line.rfind("NELEM=", 0) == 0)
      for (long n = std::stol(value(line)); n > 0 && std::getline(in, line); --n) f.elements.push_back(row(line));
    if (line.rfind("NPOIN=", 0) == 0)
      for (long n = std::stol(value(line)); n > 0 && std::getline(in, line); --n) {
        std::istringstream s(line);
        Vec3 x;
        s >> x.x() >> x.y() >> x.z();
        f.points.push_back(x);
      }
    if (line.rfind("MARKER_TAG=", 0) == 0) {
      std::string name = value(line);
      name.erase(0, name.find_first_not_of(' '));
      std::getline(in, line);
      auto& rows = f.markers[name];
      for (long n = std::stol(value(line)); n > 0 && std::getline(in, line); --n) rows.push_back(row(line));
    }
  }
  return f;
}

// The volume of a cell of topology t with corners x in galm's (Topology.h) order, each face
// a fan of triangles about its centroid and the cell a cone of those from its centroid: a
// face shared by two cells is the same surface for both, so volumes add up exactly.
inline double fanVolume(mesh::Topo t, const std::vector<Vec3>& x) {
  Vec3 cc = Vec3::Zero();
  for (const Vec3& p : x) cc += p;
  cc /= double(x.size());
  double v = 0;
  for (int i = 0; i < mesh::downCountOf(t); ++i) {
    const std::span<const int8_t> local = mesh::downVerticesOf(t, i);
    Vec3 fc = Vec3::Zero();
    for (int8_t k : local) fc += x[size_t(k)];
    fc /= double(local.size());
    for (size_t k = 0; k < local.size(); ++k)
      v += tetVolume(cc, x[size_t(local[k])], x[size_t(local[(k + 1) % local.size()])], fc);
  }
  return v;
}

// The words of an OpenFOAM list file after its FoamFile header: "N ( ... )".
inline std::string foamBody(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream all;
  all << in.rdbuf();
  std::string s = all.str();
  const size_t header = s.find("FoamFile");
  const size_t close = s.find('}', header);
  return header == std::string::npos ? s : s.substr(close + 1);
}

// The cell volumes of the polyMesh of case `dir`: the divergence theorem over each cell's
// faces, each face a fan about its centroid, its cone from the origin counted + for its
// owner and - for its neighbour (its normal points out of the owner).
inline std::vector<double> foamCellVolumes(const fs::path& dir) {
  const fs::path mesh = dir / "constant" / "polyMesh";
  std::vector<Vec3> points;
  {
    std::string body = foamBody(mesh / "points");
    for (char& c : body)
      if (c == '(' || c == ')') c = ' ';
    std::istringstream in(body);
    size_t n = 0;
    in >> n;
    points.resize(n);
    for (Vec3& p : points) in >> p.x() >> p.y() >> p.z();
  }
  std::vector<std::vector<long>> faces;
  {
    std::istringstream in(foamBody(mesh / "faces"));
    size_t n = 0;
    in >> n;
    char c;
    in >> c;  // (
    for (size_t i = 0; i < n; ++i) {
      size_t k = 0;
      in >> k >> c;  // k(
      std::vector<long> f(k);
      for (long& v : f) in >> v;
      in >> c;  // )
      faces.push_back(f);
    }
  }
  auto labels = [&](const char* name) {
    std::string body = foamBody(mesh / name);
    for (char& c : body)
      if (c == '(' || c == ')') c = ' ';
    std::istringstream in(body);
    size_t n = 0;
    in >> n;
    std::vector<long> out(n);
    for (long& v : out) in >> v;
    return out;
  };
  const std::vector<long> owner = labels("owner"), neighbour = labels("neighbour");
  long cells = 0;  // (the last cells may be only neighbours)
  for (const std::vector<long>* list : {&owner, &neighbour})
    for (long o : *list) cells = std::max(cells, o + 1);
  std::vector<Vec3> centre(size_t(cells), Vec3::Zero()), faceCentre(faces.size());
  std::vector<int> count(size_t(cells), 0);
  for (size_t i = 0; i < faces.size(); ++i) {
    Vec3 fc = Vec3::Zero();
    for (long k : faces[i]) fc += points[size_t(k)];
    faceCentre[i] = fc / double(faces[i].size());
    for (long c : {owner[i], i < neighbour.size() ? neighbour[i] : -1L})
      if (c >= 0) centre[size_t(c)] += faceCentre[i], ++count[size_t(c)];
  }
  for (size_t c = 0; c < centre.size(); ++c) centre[c] /= double(std::max(1, count[c]));
  std::vector<double> v(size_t(cells), 0.0);
  auto cone = [&](size_t i, const Vec3& apex) {
    double sum = 0;
    for (size_t k = 0; k < faces[i].size(); ++k)
      sum += tetVolume(apex, points[size_t(faces[i][k])], points[size_t(faces[i][(k + 1) % faces[i].size()])],
                       faceCentre[i]);
    return sum;
  };
  for (size_t i = 0; i < faces.size(); ++i) {
    v[size_t(owner[i])] += cone(i, centre[size_t(owner[i])]);
    if (i < neighbour.size()) v[size_t(neighbour[i])] -= cone(i, centre[size_t(neighbour[i])]);
  }
  return v;
}

}  // namespace galm::testing
