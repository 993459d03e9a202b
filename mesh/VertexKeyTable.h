#pragma once
/// \file VertexKeyTable.h
/// Edges or triangles looked up by their vertices: each key (its vertex indices, sorted) in
/// the bucket of its smallest vertex, the buckets in compressed rows. Why not a hash map: the
/// keys of a mesh are small integers with a handful of keys per vertex, so a counting sort
/// builds the table in two passes over the keys, and a lookup scans a few entries of one row;
/// std::unordered_map took 0.11 s to build for the 250,000 triangles of the engine block's
/// cavity, a node allocation each.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "common/Check.h"

namespace galm::mesh {

/// A read-only table from sorted N-vertex keys to values, bucketed by the smallest vertex.
template <size_t N, class Value>
class VertexKeyTable {
 public:
  /// The table of keys[i] -> values[i]. Each key is sorted ascending with entries in
  /// [0, vertexCount); of a repeated key, find gives the first value.
  VertexKeyTable(std::span<const std::array<int32_t, N>> keys, std::span<const Value> values, size_t vertexCount)
      : offsets_(vertexCount + 1, 0) {
    GALM_CHECK(keys.size() == values.size(), "a vertex key table needs one value per key");
    for (const auto& k : keys) {
      GALM_CHECK(k[0] >= 0 && size_t(k[N - 1]) < vertexCount, "a vertex key beyond the table's vertices");
      ++offsets_[size_t(k[0]) + 1];
    }
    for (size_t v = 0; v < vertexCount; ++v) offsets_[v + 1] += offsets_[v];
    entries_.resize(keys.size());
    std::vector<uint32_t> next(offsets_.begin(), offsets_.end() - 1);
    for (size_t i = 0; i < keys.size(); ++i) {
      Entry& e = entries_[next[size_t(keys[i][0])]++];
      std::copy(keys[i].begin() + 1, keys[i].end(), e.rest.begin());
      e.value = values[i];
    }
  }

  /// The value of key k (sorted ascending), or nullptr if the table does not have it.
  const Value* find(const std::array<int32_t, N>& k) const {
    if (k[0] < 0 || size_t(k[0]) + 1 >= offsets_.size()) return nullptr;
    for (uint32_t i = offsets_[size_t(k[0])]; i < offsets_[size_t(k[0]) + 1]; ++i)
      if (std::equal(k.begin() + 1, k.end(), entries_[i].rest.begin())) return &entries_[i].value;
    return nullptr;
  }

 private:
  struct Entry {
    std::array<int32_t, N - 1> rest;  // the key after its smallest vertex
    Value value;
  };
  std::vector<uint32_t> offsets_;  // per vertex, its first entry; then the entry count
  std::vector<Entry> entries_;     // by smallest vertex, then in the keys' order
};

}  // namespace galm::mesh
