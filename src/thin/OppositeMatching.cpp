#include "thin/OppositeMatching.h"

#include <algorithm>
#include <map>
#include <set>

#include "mesh/Modify.h"
#include "thin/ThinTopology.h"

namespace galm::thin {

using mesh::Entity;
using mesh::Mesh;

int splitForOppositeEdges(Mesh& mesh, const model::Model& model, OppositeSearch& search,
                          int through) {
  ModelClosure closure(model);
  // (vertex index, face) -> search entry (faces between two regions: see StackedWedges).
  std::map<std::pair<int, int>, size_t> entry;
  for (size_t i = 0; i < search.vertices.size(); ++i) {
    const OppositeVertex& ov = search.vertices[i];
    if (ov.opposite.valid() && ov.region < 0) entry[{ov.vertex.index, ov.face}] = i;
  }
  int splits = 0;
  std::set<Entity> touched;  // vertices of a V matched in this pass (their entries changed)
  for (Entity e : mesh.entities(1)) {
    if (!mesh.alive(e)) continue;
    EntityId on = mesh.classification(e);
    if (on.dim != 1 && on.dim != 2) continue;
    Entity a = mesh.down(e, 0), b = mesh.down(e, 1);
    for (int face : closure.facesAt(on)) {
      auto ia = entry.find({a.index, face}), ib = entry.find({b.index, face});
      if (ia == entry.end() || ib == entry.end()) continue;
      const OppositeVertex oa = search.vertices[ia->second], ob = search.vertices[ib->second];
      if (!oa.deficient(through) || !ob.deficient(through) || oa.oppositeFace != ob.oppositeFace)
        continue;
      Entity pa = oa.opposite, pb = ob.opposite;
      if (pa == pb || mesh.findEdge(pa, pb).valid()) continue;
      if (touched.count(a) || touched.count(b) || touched.count(pa) || touched.count(pb)) continue;
      const int g = oa.oppositeFace;
      // The common neighbour of pa and pb on the opposite wall closest to their segment.
      const Vec3 A = mesh.point(pa), B = mesh.point(pb), AB = B - A;
      Entity best;
      double bestDist = 0.5 * AB.norm(), bestS = 0;
      for (Entity ea : mesh.up(pa)) {
        if (!closure.onClosure(mesh.classification(ea), g)) continue;
        Entity x = otherVertex(mesh, ea, pa);
        Entity eb = mesh.findEdge(x, pb);
        if (!eb.valid() || !closure.onClosure(mesh.classification(eb), g)) continue;
        double s = (mesh.point(x) - A).dot(AB) / AB.squaredNorm();
        double d = (A + s * AB - mesh.point(x)).norm();
        if (s > 0.15 && s < 0.85 && d < bestDist) {
          bestDist = d;
          best = x;
          bestS = s;
        }
      }
      if (!best.valid()) continue;
      // Only where it makes columns: each wall triangle on the edge, (a, b, c), must find
      // (pa, x, pc) and (x, pb, pc) on the opposite wall once the edge is split.
      bool columns = true;
      int triangles = 0;
      for (Entity f : mesh.up(e)) {
        if (mesh.classification(f) != EntityId{2, face}) continue;
        ++triangles;
        Entity c = thirdVertex(mesh, f, a, b);
        auto ic = entry.find({c.index, face});
        if (ic == entry.end()) {
          columns = false;
          break;
        }
        Entity pc = search.vertices[ic->second].opposite;
        Entity t1[3] = {pa, best, pc}, t2[3] = {best, pb, pc};
        columns = columns && mesh.findEntity(mesh::Topo::Triangle, t1).valid() &&
                  mesh.findEntity(mesh::Topo::Triangle, t2).valid();
      }
      if (!columns || triangles == 0) continue;
      // Split the wall edge above it, on the edge's model entity.
      Vec3 m = mesh.point(a) + bestS * (mesh.point(b) - mesh.point(a));
      Vec2 param = Vec2::Zero();
      if (on.dim == 2) {
        model::ClosestPoint c = model.closestPointOnFace(on.tag, m, paramGuess(mesh, a, on.tag));
        m = c.point;
        param = c.param;
      } else {
        model::ClosestPoint c = model.closestPointOnEdge(on.tag, m);
        m = c.point;
        param = c.param;
      }
      std::optional<Entity> v = mesh::splitEdge(mesh, e, m, param);
      if (!v) break;
      ++splits;
      // The new vertex needs an edge to the vertex below: swap the diagonal of the
      // lateral quad (a, b, pb, pa) that separates them (A.4, any valid result).
      mesh::ModifyOptions any;
      any.swapRequiresImprovement = false;
      for (Entity x : {a, b})
        for (Entity y : {pa, pb}) {
          if (mesh.findEdge(*v, best).valid()) break;
          Entity diagonal = mesh.findEdge(x, y);
          if (diagonal.valid() && mesh.classification(diagonal).dim == 3) mesh::swapEdge(mesh, diagonal, any);
        }
      Entity path = mesh.findEdge(*v, best);
      if (!path.valid()) {
        // No edge across: undo the split by collapsing the new vertex into a (A.5).
        Entity back = mesh.findEdge(*v, a);
        if (back.valid()) mesh::collapseEdge(mesh, back, *v);
        --splits;
        break;
      }
      OppositeVertex ov;
      ov.vertex = *v;
      ov.face = face;
      ov.opposite = best;
      ov.oppositeFace = g;
      ov.path = {*v, best};
      ov.pathEntity = mesh.classification(path);
      ov.shortest = 1;
      entry[{v->index, face}] = search.vertices.size();
      search.vertices.push_back(ov);
      ++search.withOpposite;
      ++search.deficient;
      // The vertex between now has the new one straight across.
      if (auto ix = entry.find({best.index, g}); ix != entry.end()) {
        OppositeVertex& back = search.vertices[ix->second];
        back.opposite = *v;
        back.oppositeFace = face;
        back.path = {best, *v};
        back.pathEntity = ov.pathEntity;
        back.shortest = 1;
      }
      touched.insert({a, b, pa, pb, best, *v});
      break;  // the edge is gone
    }
  }
  return splits;
}

}  // namespace galm::thin
