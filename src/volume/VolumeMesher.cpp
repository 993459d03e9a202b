#include "volume/VolumeMesher.h"

#include <fcntl.h>
#include <tetgen.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <deque>
#include <iterator>
#include <string>
#include <unordered_map>

#include "common/Check.h"
#include "common/Error.h"
#include "common/Normalise.h"
#include "common/Parallel.h"
#include "volume/CanonicalFrame.h"
#include "volume/TetGenRun.h"
#include "common/Predicates.h"
#include "mesh/VertexKeyTable.h"

namespace galm::volume {

namespace {

// A triangle's point indices, sorted: its key in a VertexKeyTable.
std::array<int32_t, 3> sortedKey(int a, int b, int c) {
  std::array<int32_t, 3> v{a, b, c};
  std::sort(v.begin(), v.end());
  return v;
}

// A cavity face as TetGen's point indices, in the mesh's orientation (right-hand normal).
struct BoundaryTri {
  std::array<int, 3> v;
  int face;  // index into the cavity faces
};

}  // namespace

std::vector<CavityFace> modelCavityFaces(const mesh::Mesh& m, const FaceRegions& faceRegions) {
  std::vector<CavityFace> faces;
  for (mesh::Entity t : m.entities(2)) {
    EntityId on = m.classification(t);
    if (on.dim != 2) continue;
    GALM_CHECK(t.topo == mesh::Topo::Triangle, "the volume fill takes triangles only");
    GALM_CHECK(on.tag < int(faceRegions.size()), "face without a region entry");
    faces.push_back(CavityFace{t, faceRegions[on.tag][0], faceRegions[on.tag][1]});
  }
  return faces;
}

void fillVolume(mesh::Mesh& m, const FaceRegions& faceRegions, const VolumeOptions& opt,
                const Logger& log) {
  fillCavity(m, modelCavityFaces(m, faceRegions), opt, log);
}

namespace {

// Repairs the flat triangles of the cavity faces that may change (see FlatTriangles.h):
// triangles on model faces with nothing on either side yet, whose model face has one pair of
// sides throughout. Returns the cavity faces after the repair.
std::vector<CavityFace> repairCavityFaces(mesh::Mesh& m, const std::vector<CavityFace>& faces,
                                          const VolumeOptions& opt, const Logger& log) {
  if (opt.flatTriangles.maxAngleDeg <= 0) return faces;
  std::unordered_map<int, std::array<int, 2>> sidesOfTag;
  std::unordered_map<int, bool> mixed;
  auto candidate = [&](const CavityFace& f) {
    return m.classification(f.face).dim == 2 && m.up(f.face).empty();
  };
  for (const CavityFace& f : faces) {
    if (!candidate(f)) continue;
    const int tag = m.classification(f.face).tag;
    auto [it, fresh] = sidesOfTag.emplace(tag, std::array<int, 2>{f.below, f.above});
    if (!fresh && it->second != std::array<int, 2>{f.below, f.above}) mixed[tag] = true;
  }
  std::vector<CavityFace> kept;
  std::vector<mesh::Entity> changeable;
  for (const CavityFace& f : faces) {
    if (candidate(f) && !mixed.count(m.classification(f.face).tag))
      changeable.push_back(f.face);
    else
      kept.push_back(f);
  }
  // In the canonical frame of the faces' box, as the fill's repair (CanonicalFrame.h): its
  // swaps and splits are discrete choices that round-off of the part's units would flip.
  FlatTriangleOptions flat = opt.flatTriangles;
  std::optional<CanonicalFrame> frame;
  if (opt.scaleInvariant && !faces.empty()) {
    Eigen::AlignedBox3d box;
    for (const CavityFace& f : faces)
      for (mesh::Entity v : m.vertices(f.face)) box.extend(m.point(v));
    frame.emplace(m, normalisingFactor(box.diagonal().norm()));
    flat.closestPoint = frame->inFrame(flat.closestPoint);
  }
  const FlatTriangleStats st = repairFlatTriangles(m, changeable, flat);
  if (frame) frame->restore();
  if (st.flat > 0) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "flat triangles: %d with an angle over %g deg, %d edge swaps, %d edge splits, "
                  "%d left",
                  st.flat, opt.flatTriangles.maxAngleDeg, st.swaps, st.splits, st.left);
    log.info(line);
  }
  for (mesh::Entity t : changeable) {
    const auto& sides = sidesOfTag.at(m.classification(t).tag);
    kept.push_back(CavityFace{t, sides[0], sides[1]});
  }
  return kept;
}

}  // namespace

void repairFlatSurfaceTriangles(mesh::Mesh& m, const FaceRegions& faceRegions,
                                const VolumeOptions& opt, const Logger& log) {
  repairCavityFaces(m, modelCavityFaces(m, faceRegions), opt, log);
}

namespace {

using mesh::Entity;
using mesh::Topo;

// The cavity's boundary for TetGen: its faces' vertices numbered compactly (vertices inside
// boundary layers must not become TetGen points, or it would mesh across them) and its
// faces as triangles of those numbers.
struct CavityBoundary {
  std::vector<Entity> vertexOfPoint;  // TetGen point -> mesh vertex
  std::vector<BoundaryTri> tris;      // the cavity faces as points
};

CavityBoundary cavityBoundary(const mesh::Mesh& m, const std::vector<CavityFace>& faces) {
  CavityBoundary b;
  std::vector<int> pointOfVertex(m.capacity(Topo::Vertex), -1);
  for (int i = 0; i < int(faces.size()); ++i) {
    const Entity t = faces[i].face;
    GALM_CHECK(t.topo == Topo::Triangle && m.alive(t), "a cavity face is not a live triangle");
    auto vs = m.vertices(t);
    BoundaryTri bt{{0, 0, 0}, i};
    for (int k = 0; k < 3; ++k) {
      int& p = pointOfVertex[vs[k].index];
      if (p < 0) {
        p = int(b.vertexOfPoint.size());
        b.vertexOfPoint.push_back(vs[k]);
      }
      bt.v[k] = p;
    }
    b.tris.push_back(bt);
  }
  if (b.tris.empty()) throwMeshing("volume: the surface mesh has no boundary triangles");
  return b;
}

// The cavity faces ordered by their vertices (the sorted triple of vertex numbers). TetGen's
// result depends on the order of its input (points are numbered as faces meet them), and
// the order in which the stages before handed the faces over depends on the order of
// their local changes, which round-off can swap without changing the faces themselves
// (the same part in other units: common/Normalise.h).
std::vector<CavityFace> inVertexOrder(const mesh::Mesh& m, std::vector<CavityFace> faces) {
  auto key = [&m](const CavityFace& f) {
    std::array<int32_t, 3> k{};
    const auto vs = m.vertices(f.face);
    for (int i = 0; i < 3; ++i) k[size_t(i)] = vs[i].index;
    std::sort(k.begin(), k.end());
    return k;
  };
  std::vector<std::pair<std::array<int32_t, 3>, size_t>> order(faces.size());
  for (size_t i = 0; i < faces.size(); ++i) order[i] = {key(faces[i]), i};
  std::sort(order.begin(), order.end());
  std::vector<CavityFace> sorted(faces.size());
  for (size_t i = 0; i < faces.size(); ++i) sorted[i] = faces[order[i].second];
  return sorted;
}

// TetGen's piecewise linear complex of the boundary; facet markers are cavity face + 1.
void fillTetGenInput(const mesh::Mesh& m, const CavityBoundary& b, tetgenio& in) {
  in.firstnumber = 0;
  in.numberofpoints = int(b.vertexOfPoint.size());
  in.pointlist = new REAL[3 * in.numberofpoints];
  for (int i = 0; i < in.numberofpoints; ++i)
    for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = m.point(b.vertexOfPoint[i])[k];
  in.numberoffacets = int(b.tris.size());
  in.facetlist = new tetgenio::facet[in.numberoffacets];
  in.facetmarkerlist = new int[in.numberoffacets];
  for (int i = 0; i < in.numberoffacets; ++i) {
    tetgenio::facet& f = in.facetlist[i];
    tetgenio::init(&f);
    f.numberofpolygons = 1;
    f.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&f.polygonlist[0]);
    f.polygonlist[0].numberofvertices = 3;
    f.polygonlist[0].vertexlist = new int[3]{b.tris[i].v[0], b.tris[i].v[1], b.tris[i].v[2]};
    in.facetmarkerlist[i] = b.tris[i].face + 1;
  }
}

// Scales TetGen's input points to the canonical size and rounds them to the canonical grid
// (common/Normalise.h), so that the cavity of a part in any units gives TetGen the same
// points, bit for bit; returns the factor. The rounding moves a point by half of
// kCanonicalGridStep (1e-10 of the canonical diagonal) at most, far below any edge of a valid cavity.
double normaliseTetGenInput(tetgenio& in) {
  Eigen::AlignedBox3d box;
  for (int i = 0; i < in.numberofpoints; ++i)
    box.extend(Vec3(in.pointlist[3 * i], in.pointlist[3 * i + 1], in.pointlist[3 * i + 2]));
  const double factor = box.isEmpty() ? 1.0 : normalisingFactor(box.diagonal().norm());
  for (int i = 0; i < 3 * in.numberofpoints; ++i) in.pointlist[i] = canonicalCoordinate(factor * in.pointlist[i]);
  return factor;
}

// TetGen's switches: a PLC kept as given (Y), neighbours (n), 0-based (z), quality bounds.
std::string tetgenSwitches(const VolumeOptions& opt) {
  std::string sw = "pYnz";
  if (opt.maxRadiusEdgeRatio > 0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "q%g/%g", opt.maxRadiusEdgeRatio, opt.minDihedralDeg);
    sw += buf;
  }
  if (opt.maxVolume > 0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "a%.17g", opt.maxVolume);
    sw += buf;
  }
  if (opt.maxSteinerPoints >= 0) sw += "S" + std::to_string(opt.maxSteinerPoints);
  sw += opt.verbose ? "V" : "Q";
  return sw;
}

// --dump-tetgen: TetGen's input as BASE.node and BASE.poly. The points are written here with
// 17 significant digits, so that TetGen reads back the very doubles it was given: its own
// save_nodes prints 16, and on the bracket sample TetGen then made 10,799 tets, not the
// fill's 10,895.
void dumpTetGenInput(tetgenio& in, const std::string& baseName, const std::string& sw, const Logger& log) {
  const auto start = std::chrono::steady_clock::now();
  {
    std::FILE* nodes = std::fopen((baseName + ".node").c_str(), "w");
    if (!nodes) throwInput(baseName + ".node: cannot write TetGen's input");
    std::fprintf(nodes, "%d  3  0  0\n", in.numberofpoints);
    for (int i = 0; i < in.numberofpoints; ++i)
      std::fprintf(nodes, "%d  %.17g  %.17g  %.17g\n", i + in.firstnumber, in.pointlist[3 * i], in.pointlist[3 * i + 1],
                   in.pointlist[3 * i + 2]);
    if (std::fclose(nodes) != 0) throwInput(baseName + ".node: cannot write TetGen's input");
  }
  GALM_CHECK(in.numberofpointattributes == 0 && !in.pointmarkerlist, "the fill's TetGen input has bare points");
  std::vector<char> base(baseName.begin(), baseName.end());
  base.push_back('\0');
  // TetGen's savers print "Saving ..." on stdout, which is galm's result stream: silenced.
  std::fflush(stdout);
  const int savedStdout = dup(1), devNull = open("/dev/null", O_WRONLY);
  if (devNull >= 0) dup2(devNull, 1);
  in.save_poly(base.data());
  std::fflush(stdout);
  if (savedStdout >= 0) dup2(savedStdout, 1), close(savedStdout);
  if (devNull >= 0) close(devNull);
  if (!std::filesystem::exists(baseName + ".poly")) throwInput(baseName + ".poly: cannot write TetGen's input");
  // Its time is in the volume stage's; the benchmark takes it out again (a user without
  // --dump-tetgen does not pay it).
  char took[32];
  std::snprintf(took, sizeof took, "%.2f", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  log.info("volume: TetGen's input written to " + baseName + ".node and .poly in " + took + " s (switches " + sw + ")");
}

// TetGen keeps the input points first and unmoved (switch Y); anything else is a bug.
void checkInputPointsKept(const TetGenOutput& out, const tetgenio& in) {
  GALM_CHECK(out.pointCount() >= in.numberofpoints, "TetGen lost input points");
  for (int i = 0; i < in.numberofpoints; ++i)
    for (int k = 0; k < 3; ++k)
      if (out.points[3 * i + k] != in.pointlist[3 * i + k]) {
        // TetGen drops input points it finds coincident with others (within its relative
        // tolerance) and renumbers the rest: two boundary vertices that close are a bug.
        char where[160];
        std::snprintf(where, sizeof where, "TetGen renumbered or moved input point %d at (%.9g, %.9g, %.9g) "
                      "(switch Y; a boundary point coincident with another?)", i, in.pointlist[3 * i],
                      in.pointlist[3 * i + 1], in.pointlist[3 * i + 2]);
        GALM_CHECK(false, std::string(where));
      }
}

constexpr int kUnset = -2, kOutside = -1;

// The region of each of TetGen's tets (kOutside outside every region): seeded where a tet
// touches a boundary triangle (the side of the triangle it lies on selects the face use,
// the use gives the region), then flooded across faces that are not boundary triangles.
// The boundary triangles' points are TetGen's input points, the first `inputPoints`: a face
// with a point TetGen added is not looked up.
std::vector<int> regionsOfTets(const mesh::Mesh& m, const std::vector<CavityFace>& faces,
                               const std::vector<BoundaryTri>& tris, const TetGenOutput& out, int inputPoints) {
  std::vector<std::array<int32_t, 3>> keys(tris.size());
  std::vector<int> index(tris.size());
  for (size_t i = 0; i < tris.size(); ++i) {
    keys[i] = sortedKey(tris[i].v[0], tris[i].v[1], tris[i].v[2]);
    index[i] = int(i);
  }
  const mesh::VertexKeyTable<3, int> triOfKey(keys, index, size_t(inputPoints));

  const int nt = out.tetCount();
  const int* tv = out.tets.data();
  auto pointAt = [&](int p) { return Vec3(out.points[3 * p], out.points[3 * p + 1], out.points[3 * p + 2]); };
  std::vector<int> region(nt, kUnset);
  // Per tet face (tet * 4 + j): whether it is a boundary triangle, found once for the
  // seeding and kept for the flood.
  std::vector<char> onBoundary(size_t(nt) * 4, 0);
  std::deque<int> queue;
  for (int t = 0; t < nt; ++t) {
    for (int j = 0; j < 4; ++j) {
      int a = tv[4 * t + (j + 1) % 4], b = tv[4 * t + (j + 2) % 4], c = tv[4 * t + (j + 3) % 4];
      if (std::max({a, b, c}) >= inputPoints) continue;
      const int* tri = triOfKey.find(sortedKey(a, b, c));
      if (!tri) continue;
      onBoundary[size_t(4 * t + j)] = 1;
      const BoundaryTri& bt = tris[size_t(*tri)];
      double side = orient3d(pointAt(bt.v[0]), pointAt(bt.v[1]), pointAt(bt.v[2]), pointAt(tv[4 * t + j]));
      GALM_CHECK(side != 0.0, "flat tet on a boundary triangle");
      int r = side > 0 ? faces[bt.face].above : faces[bt.face].below;
      if (r < 0) r = kOutside;
      if (region[t] == kUnset) {
        region[t] = r;
        queue.push_back(t);
      } else if (region[t] != r) {
        const EntityId on = m.classification(faces[bt.face].face);
        throwMeshing("volume: a tet touches " +
                     (on.dim == 2 ? "model face " + std::to_string(on.tag)
                                  : std::string("the top of the boundary layers")) +
                     " from a side whose region disagrees with its other faces; the surface "
                     "mesh does not separate the regions (is the model closed?)");
      }
    }
  }
  while (!queue.empty()) {
    int t = queue.front();
    queue.pop_front();
    for (int j = 0; j < 4; ++j) {
      int n = out.neighbours[4 * t + j];
      if (n < 0) continue;
      int a = tv[4 * t + (j + 1) % 4], b = tv[4 * t + (j + 2) % 4], c = tv[4 * t + (j + 3) % 4];
      {
        // TetGen's neighbour j is the tet across the face opposite corner j; check it.
        const int* nv = tv + 4 * n;
        int shared = 0;
        for (int k = 0; k < 4; ++k) shared += (nv[k] == a) + (nv[k] == b) + (nv[k] == c);
        GALM_CHECK(shared == 3, "unexpected TetGen neighbour convention");
      }
      // Do not cross model faces.
      if (onBoundary[size_t(4 * t + j)]) continue;
      if (region[n] == kUnset) {
        region[n] = region[t];
        queue.push_back(n);
      } else if (region[n] != region[t]) {
        throwMeshing("volume: regions " + std::to_string(region[t]) + " and " +
                     std::to_string(region[n]) +
                     " meet across a face that is not on the model boundary: the surface "
                     "mesh leaks");
      }
    }
  }
  return region;
}

// Adds the vertices TetGen inserted (its points times `back`, the inverse of the input's
// scaling) and the tets inside regions, classified on their region; returns the tets made,
// sorted.
std::vector<Entity> addFillTets(mesh::Mesh& m, const TetGenOutput& out, const std::vector<Entity>& vertexOfPoint,
                                const std::vector<int>& region, const std::vector<CavityFace>& faces, double back) {
  const int inputPoints = int(vertexOfPoint.size()), nt = out.tetCount();
  const int* tv = out.tets.data();
  std::vector<Entity> vertexOf(out.pointCount());
  for (int i = 0; i < inputPoints; ++i) vertexOf[i] = vertexOfPoint[i];
  std::vector<int> regionOfPoint(out.pointCount(), kUnset);
  for (int t = 0; t < nt; ++t)
    if (region[t] >= 0)
      for (int j = 0; j < 4; ++j) regionOfPoint[tv[4 * t + j]] = region[t];
  for (int p = inputPoints; p < out.pointCount(); ++p)
    if (regionOfPoint[p] >= 0)
      vertexOf[p] = m.createVertex(back * Vec3(out.points[3 * p], out.points[3 * p + 1], out.points[3 * p + 2]),
                                   EntityId{3, regionOfPoint[p]});
  // The tets inside regions, positively ordered (in parallel), then made all at once. In
  // TetGen's order, not a spatial one (SpatialOrder.h): the fill's repairs visit tets by
  // index, and the fold repair's outcome depends on that order (in Morton order it left a
  // 176-degree tet against a flat kept triangle in the thick engine block,
  // LayerExternalThick).
  std::vector<int> keptTets;
  for (int t = 0; t < nt; ++t)
    if (region[t] >= 0) keptTets.push_back(t);
  std::vector<std::array<Entity, 4>> tetVertices(keptTets.size());
  std::vector<EntityId> tetRegion(keptTets.size());
  parallelFor(keptTets.size(), 8192, [&](size_t i) {
    const int t = keptTets[i];
    std::array<Entity, 4> vs = {vertexOf[tv[4 * t]], vertexOf[tv[4 * t + 1]], vertexOf[tv[4 * t + 2]],
                                vertexOf[tv[4 * t + 3]]};
    if (orient3d(m.point(vs[0]), m.point(vs[1]), m.point(vs[2]), m.point(vs[3])) < 0) std::swap(vs[1], vs[2]);
    tetVertices[i] = vs;
    tetRegion[i] = EntityId{3, region[t]};
  });
  // In one batch: TetGen's order is not compact in space, so smaller batches would share
  // most of their faces' vertices with earlier ones and search the mesh for those faces
  // (0.6 s of the engine block's 1.5 s). Its working arrays, about 120 bytes per fill tet,
  // stay below what TetGen's run took just before.
  // What the tets share with the mesh is the cavity's boundary: its triangles are matched
  // by their vertices rather than searched for among the layers' upward lists. (A mesh face
  // that a fill tet also has lies in the cavity's closure and the layers', so on the
  // cavity's boundary; so does a shared edge, an edge of a boundary triangle.)
  std::vector<Entity> boundary;
  boundary.reserve(faces.size());
  for (const CavityFace& f : faces) boundary.push_back(f.face);
  std::vector<Entity> made = m.buildTets(tetVertices, tetRegion, std::max<size_t>(tetVertices.size(), 1), boundary);
  std::sort(made.begin(), made.end());
  return made;
}

// The fill's repair: slivers reconnected, then folded tets against the kept boundary taken
// out by moving or inserting interior vertices, with a reconnection around them. Tets that
// existed before the fill (boundary layers: thin by design) are kept as they are; none is
// deleted before this point, so they are exactly the indices below firstNewTet, and the
// swaps' reused slots all lie above it.
void repairFill(mesh::Mesh& m, const VolumeOptions& opt, bool hadTets, int32_t firstNewTet,
                const std::vector<Entity>& fillTets, const Logger& log) {
  SliverOptions sliverOptions = opt.slivers;
  if (hadTets) sliverOptions.isFixed = [firstNewTet](Entity t) { return t.index < firstNewTet; };
  // The fill's tets are every tet that may change: the first pass looks at them, not at the
  // boundary layers' tets as well.
  sliverOptions.candidates = &fillTets;
  SliverStats slivers = removeSlivers(m, sliverOptions);
  sliverOptions.candidates = nullptr;
  char line[300];
  if (slivers.slivers > 0) {
    std::snprintf(line, sizeof line,
                  "slivers: %d tets with a dihedral angle under %g or over %g deg, %d "
                  "reconnections, %d left",
                  slivers.slivers, opt.slivers.maxDihedralToFixDeg,
                  opt.slivers.minLargeDihedralToFixDeg, slivers.swaps, slivers.left);
    log.info(line);
  }
  // Each pass starts from what the one before left bad, with what changed since, instead of
  // looking at every tet again: a tet vertex improvement treats (largest angle over its
  // bound) is one that sliver removal treats too, when its bound is not above that one.
  const bool foldsAreSlivers = opt.slivers.minLargeDihedralToFixDeg > 0 &&
                               opt.vertices.minLargeDihedralToFixDeg >= opt.slivers.minLargeDihedralToFixDeg;
  VertexImprovementOptions vertexOptions = opt.vertices;
  vertexOptions.isFixed = sliverOptions.isFixed;
  if (foldsAreSlivers) vertexOptions.candidates = &slivers.leftTets;
  VertexImprovementStats folded = improveByVertices(m, vertexOptions);
  if (folded.bad == 0) return;
  // Reconnection around the moved and new vertices, weighing folds as vertex improvement
  // does; it may still trade a near-zero angle for a fold, which a last round of vertex
  // improvement takes out.
  sliverOptions.obtuseWeight = kFoldWeight;
  if (folded.moved + folded.inserted + folded.splitFaces > 0) {
    std::vector<Entity> candidates;
    if (!folded.changedAll) {
      std::merge(slivers.leftTets.begin(), slivers.leftTets.end(), folded.changed.begin(), folded.changed.end(),
                 std::back_inserter(candidates));
      candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
      sliverOptions.candidates = &candidates;
    }
    const SliverStats again = removeSlivers(m, sliverOptions);
    vertexOptions.candidates = foldsAreSlivers ? &again.leftTets : nullptr;
    const VertexImprovementStats last = improveByVertices(m, vertexOptions);
    folded.moved += last.moved;
    folded.inserted += last.inserted;
    folded.splitFaces += last.splitFaces;
    folded.left = last.left;
    folded.leftOnFlatBoundaryTriangles = last.leftOnFlatBoundaryTriangles;
  }
  std::snprintf(line, sizeof line,
                "folded tets: %d with a dihedral angle over %g deg, %d vertices moved, %d "
                "inserted, %d model-face triangles split under caps, %d left (%d on a kept "
                "triangle with an angle over %g deg)",
                folded.bad, opt.vertices.minLargeDihedralToFixDeg, folded.moved, folded.inserted,
                folded.splitFaces, folded.left, folded.leftOnFlatBoundaryTriangles, opt.vertices.minLargeDihedralToFixDeg);
  log.info(line);
}

}  // namespace

void fillCavity(mesh::Mesh& m, const std::vector<CavityFace>& cavityFaces,
                const VolumeOptions& opt, const Logger& log) {
  const std::vector<CavityFace> faces = inVertexOrder(m, repairCavityFaces(m, cavityFaces, opt, log));
  const bool hadTets = m.count(Topo::Tet) > 0;
  const int32_t firstNewTet = m.capacity(Topo::Tet);
  const CavityBoundary boundary = cavityBoundary(m, faces);
  tetgenio in;
  fillTetGenInput(m, boundary, in);
  // With scaleInvariant, TetGen fills the cavity's canonical copy (common/Normalise.h): its
  // absolute constants would otherwise make a part in metres and in millimetres fill
  // differently.
  const double factor = opt.scaleInvariant ? normaliseTetGenInput(in) : 1.0, back = 1.0 / factor;
  VolumeOptions scaled = opt;
  if (scaled.maxVolume > 0 && opt.scaleInvariant) scaled.maxVolume = canonicalReal(scaled.maxVolume * factor * factor * factor);
  const std::string sw = tetgenSwitches(scaled);
  // The dump is what TetGen gets, the canonical copy with its switches, so that TetGen on it
  // makes this fill's tets: in model units TetGen decides otherwise on round-off (on the
  // sphere of the benchmark, 339,180 tets in 1.9 s against the fill's 337,723 in 3.1 s).
  if (!opt.dumpInput.empty()) dumpTetGenInput(in, opt.dumpInput, sw, log);
  const TetGenOutput out = runTetGen(sw, in);
  if (out.tetCount() == 0) throwMeshing("volume: TetGen made no tetrahedra");
  {
    // TetGen's own share of the volume stage (the rest is galm's bookkeeping and repairs).
    char line[160];
    std::snprintf(line, sizeof line, "tetgen: %d tets, %d points added (%.2f s)", out.tetCount(),
                  out.pointCount() - in.numberofpoints, out.seconds);
    log.info(line);
  }
  checkInputPointsKept(out, in);
  const std::vector<int> region = regionsOfTets(m, faces, boundary.tris, out, in.numberofpoints);
  // The fill's tets are made and repaired in the canonical frame, where TetGen made them
  // (CanonicalFrame.h); the frame moves the mesh back when it goes, on an error too.
  std::optional<CanonicalFrame> frame;
  VolumeOptions repair = opt;
  if (opt.scaleInvariant) {
    frame.emplace(m, factor);
    repair.vertices.closestPoint = frame->inFrame(opt.vertices.closestPoint);
  }
  const std::vector<Entity> fillTets = addFillTets(m, out, boundary.vertexOfPoint, region, faces, frame ? 1.0 : back);
  if (fillTets.empty()) throwMeshing("volume: no tetrahedron lies inside a model region");
  repairFill(m, repair, hadTets, firstNewTet, fillTets, log);
  if (frame) frame->restore();
  if (opt.verbose)
    log.info("volume: TetGen -" + sw + ": " + std::to_string(fillTets.size()) + " tets, " +
             std::to_string(out.pointCount() - in.numberofpoints) + " interior points");
}

}  // namespace galm::volume
