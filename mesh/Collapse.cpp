// Edge collapse (A.5): every entity containing the removed vertex but not the kept one is
// rebuilt with the kept vertex in the removed one's place (same position in its vertex list,
// so orientation is kept); entities containing both disappear; rules 3 and 4 guarantee that
// a rebuilt entity that already exists is a legitimate merge and not a fold.
#include <algorithm>

#include "common/Check.h"
#include "mesh/Modify.h"
#include "mesh/ModifyDetail.h"

namespace galm::mesh {

namespace {

using detail::Planned;

bool contains(const EntityList& list, Entity v) {
  return std::find(list.begin(), list.end(), v) != list.end();
}

// Rules 1 and 2 of A.5, on the classifications of the two vertices and of the edge. Rule 2a
// is read as "the removed vertex is on a model entity of higher or equal order".
bool classificationAllows(EntityId removed, EntityId kept, EntityId edge) {
  if (removed.dim == kept.dim) return removed == kept && edge == removed;
  if (removed.dim < kept.dim) return false;
  return edge == removed;
}

// Rule 3's face classification, read for edges on model edges too (whose faces are never on
// the edge's entity): the face must be on the edge's model entity or on a higher-dimensional
// one; the two edges it merges are checked with the other merges below.
bool faceClassOk(EntityId face, EntityId edge) {
  return face == edge || face.dim > edge.dim;
}

}  // namespace

bool collapseEdge(Mesh& mesh, Entity edge, Entity remove, const ModifyOptions& options) {
  GALM_CHECK(edge.topo == Topo::Edge && mesh.alive(edge), "collapseEdge needs a live edge");
  const Entity e0 = mesh.down(edge, 0), e1 = mesh.down(edge, 1);
  GALM_CHECK(remove == e0 || remove == e1, "the removed vertex is not an end of the edge");
  const Entity keep = remove == e0 ? e1 : e0;
  const EntityId edgeOn = mesh.classification(edge);
  if (!classificationAllows(mesh.classification(remove), mesh.classification(keep), edgeOn))
    return false;

  // Everything around the removed vertex; only simplices are handled.
  std::vector<Entity> star = detail::upwardClosure(mesh, remove);
  for (Entity e : star)
    if (!detail::isSimplex(e.topo)) return false;
  const bool volume = mesh.countDim(3) > 0;

  // Rule 3: a vertex linked to both ends must bound a face with the edge.
  for (Entity e : mesh.up(remove)) {
    const Entity z = mesh.down(e, 0) == remove ? mesh.down(e, 1) : mesh.down(e, 0);
    if (z == keep || !mesh.findEdge(keep, z).valid()) continue;
    Entity tri[3] = {remove, keep, z};
    const Entity face = mesh.findEntity(Topo::Triangle, tri);
    if (!face.valid() || !faceClassOk(mesh.classification(face), edgeOn)) return false;
  }

  // Rule 4: faces (remove, u, w) and (keep, u, w) must bound a region, and not both be on
  // model faces (the region between them would flatten onto the boundary).
  for (Entity f : star) {
    if (f.dim() != 2) continue;
    const EntityList fv = mesh.vertices(f);
    if (contains(fv, keep)) continue;
    Entity other[3];
    int k = 0;
    for (Entity v : fv) other[k++] = v == remove ? keep : v;
    const Entity twin = mesh.findEntity(Topo::Triangle, other);
    if (!twin.valid()) continue;
    if (!volume) return false;  // two triangles would coincide
    Entity quad[4] = {remove, keep, Entity{}, Entity{}};
    k = 2;
    for (Entity v : fv)
      if (v != remove) quad[k++] = v;
    if (!mesh.findEntity(Topo::Tet, quad).valid()) return false;
    if (mesh.classification(f).dim == 2 && mesh.classification(twin).dim == 2) return false;
  }

  // The rebuilt entities, checked for validity and for duplicates a rule did not foresee.
  const detail::Positions now(mesh, Entity{}, Vec3::Zero());
  std::vector<Planned> plans;
  std::vector<Entity> doomed{remove};
  std::vector<std::pair<Entity, EntityId>> reclassified;
  for (Entity e : star) {
    doomed.push_back(e);
    const EntityList ev = mesh.vertices(e);
    if (contains(ev, keep)) continue;
    Planned p = detail::planOf(e.topo, mesh.classification(e), ev);
    for (int i = 0; i < p.count; ++i)
      if (p.verts[i] == remove) p.verts[i] = keep;
    const Vec3 before = e.topo == Topo::Triangle
                            ? detail::normalOf(std::span(ev.begin(), ev.end()), now)
                            : Vec3::Zero();
    if (!detail::plannedValid(p, now, before, options)) return false;
    const Entity existing = mesh.findEntity(p.topo, p.vertices());
    if (existing.valid()) {
      // Merged into an entity that stays (rules 3 and 4 vouched for it). The survivor keeps
      // the lower-order classification of the two, so that a merged edge of a model edge or
      // a merged face of a model face still discretises it; equal orders must agree.
      if (e.dim() == 3) return false;
      const EntityId mine = p.on, theirs = mesh.classification(existing);
      if (mine.dim == theirs.dim && mine != theirs) return false;
      if (mine.dim < theirs.dim) reclassified.emplace_back(existing, mine);
      continue;
    }
    plans.push_back(p);
  }
  detail::replaceCavity(mesh, std::move(doomed), std::move(plans));
  for (auto [e, on] : reclassified) mesh.reclassify(e, on);
  return true;
}

}  // namespace galm::mesh
