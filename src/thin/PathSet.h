#pragma once
/// \file PathSet.h
/// The edge paths of the column method (thesis 12.1): from a boundary vertex to its
/// opposite vertex, split as their edges split.

#include <map>
#include <utility>
#include <vector>

#include "mesh/Mesh.h"

namespace galm::thin {

/// An edge path: its vertices from the reference wall to the opposite one.
using Path = std::vector<mesh::Entity>;

/// Edge paths through the thickness that may share edges, kept up to date while edges
/// split: a split edge gets its new vertex in every path through it.
class PathSet {
 public:
  /// Adds a path (its vertices in order); returns its id.
  int add(Path p) {
    int id = int(paths_.size());
    for (size_t i = 0; i + 1 < p.size(); ++i) users_[key(p[i], p[i + 1])].push_back(id);
    paths_.push_back(std::move(p));
    return id;
  }
  /// Path `id`.
  const Path& operator[](int id) const { return paths_[id]; }
  /// Number of paths.
  int size() const { return int(paths_.size()); }
  /// Edge (u, w) was split by m: every path through it gets m.
  void split(mesh::Entity u, mesh::Entity w, mesh::Entity m) {
    auto it = users_.find(key(u, w));
    if (it == users_.end()) return;
    std::vector<int> ids = std::move(it->second);
    users_.erase(it);
    for (int id : ids) {
      Path& p = paths_[id];
      for (size_t i = 0; i + 1 < p.size(); ++i)
        if (key(p[i], p[i + 1]) == key(u, w)) {
          p.insert(p.begin() + i + 1, m);
          break;
        }
      users_[key(u, m)].push_back(id);
      users_[key(m, w)].push_back(id);
    }
  }

 private:
  static std::pair<mesh::Entity, mesh::Entity> key(mesh::Entity a, mesh::Entity b) {
    return a < b ? std::pair{a, b} : std::pair{b, a};
  }
  std::vector<Path> paths_;
  std::map<std::pair<mesh::Entity, mesh::Entity>, std::vector<int>> users_;
};

}  // namespace galm::thin
