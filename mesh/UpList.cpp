#include "mesh/UpList.h"

#include <utility>

#include "common/Memory.h"

namespace galm::mesh {

namespace {

// Slab sizes in handles: an eighth of what the pool holds, so that the slabs not yet handed
// out (faulted in, so resident) stay within an eighth of it, between 1 MB and 32 MB.
constexpr size_t kMinSlab = size_t(1) << 18;
constexpr size_t kMaxSlab = size_t(1) << 23;

}  // namespace

UpListPool& UpListPool::operator=(UpListPool&& o) noexcept {
  if (this == &o) return *this;
  slabs_ = std::move(o.slabs_);
  next_ = std::exchange(o.next_, nullptr);
  left_ = std::exchange(o.left_, 0);
  held_ = std::exchange(o.held_, 0);
  free_ = std::exchange(o.free_, {});
  o.slabs_.clear();
  return *this;
}

void UpListPool::addSlab(uint32_t capacity) {
  const size_t handles = std::max(size_t(capacity), std::clamp(held_ / 8, kMinSlab, kMaxSlab));
  slabs_.emplace_back(new uint32_t[handles]);
  next_ = slabs_.back().get();
  left_ = handles;
  held_ += handles;
  prefault(next_, handles * sizeof(uint32_t));
}

}  // namespace galm::mesh
