#pragma once
/// \file Topology.h
/// Mesh entity topologies and their canonical local numbering, drawn once here. Tets come
/// first; quads, prisms and pyramids have their tables from the start so that hybrid
/// boundary layers are an addition, not a rewrite.
///
/// Orientation convention: an element has positive volume when, for a tet (0,1,2,3),
/// det[x1-x0, x2-x0, x3-x0] > 0; faces listed below are numbered so that their
/// right-hand normals point out of the element.
///
/// ```
///  Triangle     Quad         Tet (3 above 0-1-2)   Prism (3-4-5 above 0-1-2)   Pyramid (4 above)
///     2        3-----2            3                  3-------5                    4
///     | .      |     |           /|.                 |.     /|                  /| .
///     |   .    |     |          / |  .               |  4    |                 / |   .
///     0-----1  0-----1         0--|----2             0--|----2               3-|-----2
///                               . | /                 . |   /                |  |   /
///                                 1                     1                    0-------1
///  edges: tri  (0,1)(1,2)(2,0)            tet (0,1)(1,2)(2,0)(0,3)(1,3)(2,3)
///         prism (0,1)(1,2)(2,0)(0,3)(1,4)(2,5)(3,4)(4,5)(5,3)
///         pyramid (0,1)(1,2)(2,3)(3,0)(0,4)(1,4)(2,4)(3,4)
///  faces: tet  (0,2,1)(0,1,3)(1,2,3)(2,0,3)
///         prism (0,2,1)(0,1,4,3)(1,2,5,4)(2,0,3,5)(3,4,5)
///         pyramid (0,3,2,1)(0,1,4)(1,2,4)(2,3,4)(3,0,4)
/// ```

#include <cstdint>
#include <span>

namespace galm::mesh {

/// The shape of a mesh entity.
enum class Topo : uint8_t { Vertex, Edge, Triangle, Quad, Tet, Prism, Pyramid };

/// Number of topologies.
inline constexpr int kTopoCount = 7;

// Per topology, in enum order (inline: these are on every mesh query's path).
inline constexpr int8_t kDimOf[kTopoCount] = {0, 1, 2, 2, 3, 3, 3};
inline constexpr int8_t kVertexCountOf[kTopoCount] = {1, 2, 3, 4, 4, 6, 5};
inline constexpr int8_t kDownCountOf[kTopoCount] = {0, 2, 3, 4, 4, 5, 5};

/// Dimension of a topology (0..3).
inline int dimOf(Topo t) { return kDimOf[int(t)]; }
/// Number of vertices of a topology.
inline int vertexCountOf(Topo t) { return kVertexCountOf[int(t)]; }
/// Number of one-level-down entities (edge: 2 vertices, tri: 3 edges, tet: 4 tris, ...).
inline int downCountOf(Topo t) { return kDownCountOf[int(t)]; }
/// Name ("vertex", "edge", "triangle", ...).
const char* nameOf(Topo t);

// The topology of each one-level-down entity, per topology (unused slots: Vertex).
inline constexpr Topo kDownTopoOf[kTopoCount][5] = {
    {},
    {Topo::Vertex, Topo::Vertex},
    {Topo::Edge, Topo::Edge, Topo::Edge},
    {Topo::Edge, Topo::Edge, Topo::Edge, Topo::Edge},
    {Topo::Triangle, Topo::Triangle, Topo::Triangle, Topo::Triangle},
    {Topo::Triangle, Topo::Quad, Topo::Quad, Topo::Quad, Topo::Triangle},
    {Topo::Quad, Topo::Triangle, Topo::Triangle, Topo::Triangle, Topo::Triangle}};

/// Topology of the i-th one-level-down entity of t (e.g. prism face 1 is a Quad).
inline Topo downTopoOf(Topo t, int i) { return kDownTopoOf[int(t)][i]; }
/// Local vertices of the i-th one-level-down entity of t, in the order given above
/// (for an edge of a face, for a face of an element; for an edge: its vertex i).
std::span<const int8_t> downVerticesOf(Topo t, int i);

/// Number of edges of a topology (its one-level-down count for faces, more for elements).
int edgeCountOf(Topo t);
/// Local vertices (a, b) of the i-th edge of t.
std::span<const int8_t> edgeVerticesOf(Topo t, int i);

}  // namespace galm::mesh
