#pragma once
// A reader of CGNS files for the tests, through libcgns's reading calls (not galm's writer).
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <cgnslib.h>

#include "common/Vec.h"

namespace galm::testing {

struct CgnsFile {
  std::vector<Vec3> points;
  std::map<int, std::vector<std::vector<cgsize_t>>> elements;  // element type -> connectivity (1-based)
  std::map<std::string, std::pair<int, cgsize_t>> bcs;         // name -> (type, points)
  std::map<std::string, int> familyBc;                         // family -> its BC type
};

inline CgnsFile readCgns(const std::string& path) {
  CgnsFile f;
  int fn = 0;
  EXPECT_EQ(cg_open(path.c_str(), CG_MODE_READ, &fn), CG_OK) << cg_get_error();
  char name[33];
  cgsize_t size[3];
  EXPECT_EQ(cg_zone_read(fn, 1, 1, name, size), CG_OK);
  const size_t points = static_cast<size_t>(size[0]);
  std::vector<double> x(points), y(points), z(points);
  cgsize_t lo = 1, hi = size[0];
  cg_coord_read(fn, 1, 1, "CoordinateX", CGNS_ENUMV(RealDouble), &lo, &hi, x.data());
  cg_coord_read(fn, 1, 1, "CoordinateY", CGNS_ENUMV(RealDouble), &lo, &hi, y.data());
  cg_coord_read(fn, 1, 1, "CoordinateZ", CGNS_ENUMV(RealDouble), &lo, &hi, z.data());
  for (size_t i = 0; i < x.size(); ++i) f.points.emplace_back(x[i], y[i], z[i]);
  int sections = 0;
  cg_nsections(fn, 1, 1, &sections);
  for (int s = 1; s <= sections; ++s) {
    CGNS_ENUMT(ElementType_t) type;
    cgsize_t start, end;
    int nbndry, parent;
    cg_section_read(fn, 1, 1, s, name, &type, &start, &end, &nbndry, &parent);
    int npe = 0;
    cg_npe(type, &npe);
    std::vector<cgsize_t> conn(size_t((end - start + 1) * npe));
    cg_elements_read(fn, 1, 1, s, conn.data(), nullptr);
    for (size_t i = 0; i < conn.size(); i += size_t(npe))
      f.elements[int(type)].emplace_back(conn.begin() + long(i), conn.begin() + long(i) + npe);
  }
  int bcs = 0;
  cg_nbocos(fn, 1, 1, &bcs);
  for (int b = 1; b <= bcs; ++b) {
    CGNS_ENUMT(BCType_t) type;
    CGNS_ENUMT(PointSetType_t) ptset;
    cgsize_t npnts, normalListSize;
    int normalIndex[3], ndataset;
    CGNS_ENUMT(DataType_t) normalType;
    cg_boco_info(fn, 1, 1, b, name, &type, &ptset, &npnts, normalIndex, &normalListSize, &normalType, &ndataset);
    f.bcs[name] = {int(type), npnts};
  }
  int families = 0;
  cg_nfamilies(fn, 1, &families);
  for (int k = 1; k <= families; ++k) {
    int nbc = 0, ngeo = 0;
    cg_family_read(fn, 1, k, name, &nbc, &ngeo);
    if (nbc > 0) {
      char bcName[33];
      CGNS_ENUMT(BCType_t) type;
      cg_fambc_read(fn, 1, k, 1, bcName, &type);
      f.familyBc[name] = int(type);
    }
  }
  cg_close(fn);
  return f;
}

}  // namespace galm::testing
