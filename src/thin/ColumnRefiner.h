#pragma once
/// \file ColumnRefiner.h
/// The state of refineThroughThickness (StackedWedges.h), internal to src/thin: the columns
/// between wall triangles and their opposite faces, the sub-quads of their lateral sides,
/// and the steps that take them from the search to the rebuilt mesh. Each step is defined
/// in the file of its concept:
///   - ColumnCandidates.cpp: which wall triangles start a column; their paths moved onto
///     straight lines (13.1.1) and split to N edges (12.1);
///   - ColumnStructure.cpp: a column's tets and the triangulation of its sides on the
///     current mesh, and whether each side is free, shared or fixed by the mesh around;
///   - ColumnDirections.cpp: the plan, one diagonal per sub-quad with no cyclic wedge
///     (12.3, Rule 1), waves to a free side and centroid splits (12.3.2);
///   - ColumnRebuild.cpp: the new tets of each column, checked, then committed.

#include <array>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/ModelGeometry.h"
#include "thin/OppositeVertices.h"
#include "thin/PathSet.h"
#include "thin/StackedWedges.h"
#include "thin/Waves.h"
#include "thin/WedgeSweep.h"

namespace galm::thin {

/// A column (Fig. 12.3): three paths from the corners of a wall triangle to their opposite
/// vertices, and the tets between them.
struct Column {
  std::array<int, 3> path{};        ///< path ids for a, b, c (base first)
  std::vector<mesh::Entity> tets;   ///< current tets of the column
  EntityId region;                  ///< the model region of its tets
  std::array<SideType, 3> type{};   ///< sides ab, bc, ca
  std::array<std::vector<int>, 3> quad;  ///< per side, per level: quad id
  std::array<SideOrder, 3> order;   ///< current triangulation of each side
  std::array<int, 3> boundaryFace{-1, -1, -1};  ///< model face of each boundary side
  bool keep = false;                ///< left as split
  int sharedTops = 0;               ///< paths ending at another path's end (12.2.2): 0, 1, 2
  bool dropped = false;             ///< the same volume as other columns: ignored
  const char* why = nullptr;        ///< why it was left as it is
  /// A column on a wave (Waves.h): its entry side is fixed (by the mesh around, or by the
  /// previous column of the wave), its exit side takes what the sweep gives.
  int wave = -1, entry = -1, exit = -1, next = -1;
  /// Split at the centroids of its base and top (Fig. 12.12b): its sides are taken as they
  /// come (fixed, or from the plan).
  bool split = false;
  Path z;  ///< a split column's centroid path, made when the column is planned
};

/// One sub-quad (a level of a lateral side), shared by up to two wedges, with its diagonal.
/// Keyed by its corners, so that columns that see it from opposite walls (at levels k and
/// N - 1 - k) share one variable.
struct Quad {
  std::vector<std::pair<int, int>> wedges;  ///< (column, level)
  bool diagThroughMin = true;  ///< the diagonal through the smallest vertex id of the four
  bool fixed = false;          ///< constrained by the mesh around
  bool boundary = false;       ///< on a free boundary strip of a model face
};

/// The new tets and boundary triangles of one column, before the mesh is touched.
struct ColumnPlan {
  std::set<std::array<mesh::Entity, 3>> exitStrip;  ///< a wave column's exit side (sorted triples)
  std::vector<std::array<mesh::Entity, 4>> tets;    ///< positively ordered
  std::vector<std::pair<int, std::array<mesh::Entity, 3>>> boundaryTris;  ///< model face, vertices
  std::vector<mesh::Entity> replacedFaces;  ///< a split column's base and top triangles
};

/// Splits the deficient paths of a search and rebuilds the columns along them as stacked
/// wedges (refineThroughThickness).
class ColumnRefiner {
 public:
  /// A refinement of `mesh` along the deficient paths of `search` (made on this mesh).
  ColumnRefiner(mesh::Mesh& mesh, const model::Model& model, const OppositeSearch& search,
                const StackOptions& options)
      : mesh_(mesh), model_(model), search_(search), n_(options.through),
        levels_(pathLevels(options.through, options.wallRatio)) {}

  /// Runs every step and says what was done.
  StackResult run();

 private:
  using Entity = mesh::Entity;

  // ---- ColumnCandidates.cpp ----------------------------------------------------------
  /// Columns from every wall triangle whose corners have deficient paths no longer than N
  /// and whose opposite face (or edge, or vertex: 12.2.2) exists; faces between two
  /// regions are left to the thin bodies (a column there would have to know its side).
  void findCandidates();
  /// The path id of search entry `entry`, added on first use.
  int pathFor(int entry);
  /// 13.1.1: the opposite vertex moves as close as it can on its model entity to the
  /// reference vertex (A.6, with bisection back towards where it was); where it cannot,
  /// the reference vertex moves towards the opposite one. Then the path's inner vertices
  /// (in the region) move onto the line between them. An opposite vertex shared by
  /// several paths stays.
  void reposition();
  /// Moves vertex x to the point of its model entity closest to `to`; true if it moved.
  bool moveTowards(Entity x, const Vec3& to, const ModelGeometry& geometry);
  /// 12.1: splits the longest edge of each short path until it has N edges.
  void splitPaths();

  // ---- ColumnStructure.cpp -----------------------------------------------------------
  /// Finds each column's tets and side triangulations on the current mesh. Before the
  /// splits (`split` false) paths may have any number of edges up to N; after, exactly N.
  void collectColumns(bool split);
  /// True if side t of column a and side s of column b join the same two paths.
  bool sameSide(const Column& a, int t, const Column& b, int s) const;
  /// The other column on (shared) side s of column ci and its side facing ci, or {-1, -1}.
  std::pair<int, int> across(int ci, int s) const;
  /// True if the column's tets fill a stack of wedges: 3N tets, every lateral face in a
  /// strip; records the order of each side.
  bool wedgeStructure(Column& c);
  /// Types each side of column ci: boundary (one model face), shared with one other
  /// column, or constrained by tets that stay.
  void classifySides(int ci);
  /// Columns kept as split become the mesh around their neighbours: sides typed again.
  void reclassifyAll();

  // ---- ColumnDirections.cpp ----------------------------------------------------------
  /// Waves (Waves.h) from the columns next to tets that stay; those without a route are
  /// split at their centroids or left. Only then are paths split.
  void routeWaves();
  /// Corners of sub-quad `level` of side s of column c: (x_k, x_k+1, y_k, y_k+1).
  std::array<Entity, 4> corners(const Column& c, int s, int level) const;
  /// True if the diagonal of the sub-quad makes path x step first ((x_k+1, y_k)).
  static bool xFirst(const std::array<Entity, 4>& q, bool diagThroughMin);
  /// The diagonal (through the smallest vertex id or not) that makes path x step first
  /// when `xFirstWanted`.
  static bool diagThroughMinFor(const std::array<Entity, 4>& q, bool xFirstWanted);
  /// Quad id of level k of side s of column c.
  int quadOf(const Column& c, int s, int k) const;
  /// Registers every column's sub-quads, shared by corners, with the fixed diagonals.
  void registerQuads();
  /// The plan: one direction problem over every wedge and sub-quad (DiagonalDirections.h),
  /// round after round, splitting or leaving the columns that stay cyclic.
  void plan();
  /// Marks column ci to be split at its centroids (Fig. 12.12b); false if it cannot be (its
  /// top is an edge or a vertex: 12.2.2) or if that would not help: a fixed side that is
  /// not already a zigzag of N levels is a fan once its paths are split, with an edge
  /// straight across the thickness, so the column would stay deficient with new vertices.
  bool markSplit(int ci);
  /// Leaves column ci as it is, says why, and counts it.
  void leave(int ci, const char* why, int& counter);
  /// The zigzag a free side gets from its quads' diagonals.
  SideOrder zigzagOf(const Column& c, int s) const;

  // ---- ColumnRebuild.cpp -------------------------------------------------------------
  /// The order of side s of column c that the triangles `strip` (sorted vertex triples)
  /// make, or nullopt if they do not make one.
  std::optional<SideOrder> orderFromStrip(const Column& c, int s,
                                          const std::set<std::array<Entity, 3>>& strip) const;
  /// The sweep of a wave column: its entry side (fixed) and its third side (fixed by the
  /// mesh around, else a zigzag) merged through their common path; the exit side is what
  /// results. Each segment between two steps of the common path takes the entry side's
  /// steps and the third side's steps alternately.
  std::optional<std::array<SideOrder, 3>> waveSides(const Column& c, const SideOrder& entry) const;
  /// The tets of column c swept with the sides `given` (default: the plan's zigzags), or
  /// nullopt if one would be inverted or flatter than the column's.
  std::optional<ColumnPlan> planColumn(const Column& c,
                                       const std::optional<std::array<SideOrder, 3>>& given = std::nullopt);
  /// A split column (Fig. 12.12b): the centroid path z from the base's centroid to the
  /// top's, and three columns (P_i, P_i+1, z) whose new sides centroidSplitSides chooses.
  std::optional<ColumnPlan> planSplit(int ci);
  /// The largest dihedral angle a rebuilt tet of c may have: the worst of its tets', or 170.
  double worstAllowed(const Column& c) const;
  /// Where vertex v will be after the rebuild.
  Vec3 target(Entity v) const;
  /// Equidistributed (or clustered) positions along the line between the ends (13.2).
  void computeTargets();
  /// Plans every column and wave, leaves those that fail and plans again, then commits.
  void rebuild();
  /// Replaces the planned columns' tets and lateral faces by the plans'.
  void commit(const std::vector<std::pair<int, ColumnPlan>>& plans);
  /// True if boundary face f lies on the paths of a planned column's boundary side.
  bool isLateralBoundary(Entity f, const std::vector<std::pair<int, ColumnPlan>>& plans);
  /// True if e is an edge of a column's path.
  bool isPathEdge(Entity e);

  mesh::Mesh& mesh_;
  const model::Model& model_;
  const OppositeSearch& search_;
  int n_;                        ///< N_t
  std::vector<double> levels_;   ///< node levels along a path, 0 to 1
  PathSet paths_;
  std::map<int, int> pathOfEntry_;       ///< search entry -> path id
  std::vector<Column> columns_;
  std::vector<Quad> quads_;
  std::map<Entity, int> columnOfTet_;    ///< tet -> the column it belongs to
  std::map<int, int> zPath_;             ///< split column -> its centroid path's id
  std::map<Entity, std::pair<Vec3, Vec2>> targets_;  ///< path vertex -> its new place
  std::set<Entity> lateralFaces_, pathEdges_;        ///< caches of commit
  StackResult result_;
};

}  // namespace galm::thin
