#include "thin/ThinTopology.h"

#include <algorithm>
#include <map>
#include <sstream>

namespace galm::thin {

std::string pointText(const Vec3& x) {
  std::ostringstream o;
  o << "(" << x.x() << ", " << x.y() << ", " << x.z() << ")";
  return o.str();
}

using mesh::Entity;
using mesh::Mesh;
using mesh::Topo;

ModelClosure::ModelClosure(const model::Model& model) {
  int nf = model.count(2), ne = model.count(1), nv = model.count(0);
  ofEdge_.resize(ne);
  ofVertex_.resize(nv);
  ofFace_.resize(nf);
  for (int f = 0; f < nf; ++f) {
    ofFace_[f] = {f};
    for (int e : model.boundary({2, f})) {
      if (e < 0 || e >= ne) continue;
      ofEdge_[e].push_back(f);
      for (int v : model.boundary({1, e}))
        if (v >= 0 && v < nv) ofVertex_[v].push_back(f);
    }
  }
  for (auto* lists : {&ofEdge_, &ofVertex_})
    for (auto& l : *lists) {
      std::sort(l.begin(), l.end());
      l.erase(std::unique(l.begin(), l.end()), l.end());
    }
}

const std::vector<int>& ModelClosure::facesAt(EntityId e) const {
  auto pick = [&](const std::vector<std::vector<int>>& v) -> const std::vector<int>& {
    return e.tag >= 0 && e.tag < int(v.size()) ? v[e.tag] : none_;
  };
  switch (e.dim) {
    case 0: return pick(ofVertex_);
    case 1: return pick(ofEdge_);
    case 2: return pick(ofFace_);
    default: return none_;
  }
}

bool ModelClosure::onClosure(EntityId e, int face) const {
  const std::vector<int>& f = facesAt(e);
  return std::binary_search(f.begin(), f.end(), face);
}

std::vector<Entity> chainAlongEdge(const Mesh& mesh, Entity from, EntityId edge, size_t limit) {
  std::vector<Entity> chain{from};
  Entity previous;
  while (chain.size() < limit) {
    Entity next;
    for (Entity e : mesh.up(chain.back()))
      if (mesh.classification(e) == edge && otherVertex(mesh, e, chain.back()) != previous)
        next = otherVertex(mesh, e, chain.back());
    if (!next.valid()) break;
    previous = chain.back();
    chain.push_back(next);
  }
  return chain;
}

Entity otherVertex(const Mesh& mesh, Entity edge, Entity v) {
  Entity a = mesh.down(edge, 0);
  return a == v ? mesh.down(edge, 1) : a;
}

Entity thirdVertex(const Mesh& mesh, Entity face, Entity a, Entity b) {
  for (Entity x : mesh.vertices(face))
    if (x != a && x != b) return x;
  return Entity();
}

std::optional<Vec2> paramGuess(const Mesh& mesh, Entity v, int face) {
  if (mesh.classification(v) == EntityId{2, face}) return mesh.param(v);
  for (Entity e : mesh.up(v)) {
    Entity j = otherVertex(mesh, e, v);
    if (mesh.classification(j) == EntityId{2, face}) return mesh.param(j);
  }
  return std::nullopt;
}

std::vector<Entity> facesAround(const Mesh& mesh, Entity v) {
  std::vector<Entity> out;
  for (Entity e : mesh.up(v))
    for (Entity f : mesh.up(e)) out.push_back(f);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<Entity> tetsAround(const Mesh& mesh, Entity v) {
  std::vector<Entity> out;
  for (Entity f : facesAround(mesh, v))
    for (Entity t : mesh.up(f)) out.push_back(t);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Vec3 outwardNormal(const Mesh& mesh, Entity v, int face, int region) {
  Vec3 sum = Vec3::Zero();
  for (Entity f : facesAround(mesh, v)) {
    if (mesh.classification(f) != EntityId{2, face} || mesh.up(f).empty()) continue;
    mesh::EntityList fv = mesh.vertices(f);
    const Vec3 &a = mesh.point(fv[0]), &b = mesh.point(fv[1]), &c = mesh.point(fv[2]);
    Vec3 n = (b - a).cross(c - a);
    // Point it away from the fourth vertex of the (region's) first tet.
    Entity tet = mesh.up(f)[0];
    if (region >= 0) {
      tet = Entity();
      for (Entity t : mesh.up(f))
        if (mesh.classification(t) == EntityId{3, region}) tet = t;
      if (!tet.valid()) continue;
    }
    for (Entity x : mesh.vertices(tet))
      if (x != fv[0] && x != fv[1] && x != fv[2]) {
        if (n.dot(mesh.point(x) - a) > 0) n = -n;
        break;
      }
    sum += n;
  }
  double len = sum.norm();
  return len > 0 ? Vec3(sum / len) : Vec3::Zero();
}

namespace {

bool allowed(const Mesh& mesh, Entity edge, EntityId on) {
  EntityId c = mesh.classification(edge);
  return on.dim == 3 ? c.dim == 3 && c.tag == on.tag : c == on;
}

// Breadth-first distances from `from` up to `depth` edges, with parents.
std::map<Entity, std::pair<int, Entity>> bfs(const Mesh& mesh, Entity from, EntityId on,
                                             int depth) {
  std::map<Entity, std::pair<int, Entity>> dist{{from, {0, Entity()}}};
  std::vector<Entity> frontier{from};
  for (int d = 1; d <= depth && !frontier.empty(); ++d) {
    std::vector<Entity> next;
    for (Entity v : frontier)
      for (Entity e : mesh.up(v)) {
        if (!allowed(mesh, e, on)) continue;
        Entity j = otherVertex(mesh, e, v);
        auto [it, inserted] = dist.try_emplace(j, d, v);
        if (inserted) next.push_back(j);
        else if (it->second.first == d && v < it->second.second) it->second.second = v;
      }
    std::sort(next.begin(), next.end());
    frontier = std::move(next);
  }
  return dist;
}

}  // namespace

std::vector<Entity> shortestPath(const Mesh& mesh, Entity a, Entity b, EntityId on,
                                 int maxEdges) {
  if (maxEdges < 1) return {};
  if (a == b) return {a};
  int da = (maxEdges + 1) / 2, db = maxEdges / 2;
  auto fa = bfs(mesh, a, on, da);
  auto fb = bfs(mesh, b, on, db);
  Entity meet;
  int best = maxEdges + 1;
  for (const auto& [v, d] : fa) {
    auto it = fb.find(v);
    if (it == fb.end()) continue;
    int len = d.first + it->second.first;
    if (len < best) {
      best = len;
      meet = v;
    }
  }
  if (!meet.valid()) return {};
  std::vector<Entity> path;
  for (Entity x = meet; x.valid(); x = fa.at(x).second) path.push_back(x);
  std::reverse(path.begin(), path.end());
  for (Entity x = fb.at(meet).second; x.valid(); x = fb.at(x).second) path.push_back(x);
  return path;
}

}  // namespace galm::thin
