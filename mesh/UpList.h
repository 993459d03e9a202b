#pragma once
/// \file UpList.h
/// The upward adjacency of one mesh entity, in 16 bytes: handles packed in 4 bytes each (the
/// topology in the top bits, the index below), up to two inline (a face's two regions, the
/// common case by far), more in a block of the mesh's UpListPool. The upward lists are most
/// of the mesh database's memory per tet, and filling them is most of a bulk build's serial
/// time, so their blocks come from a pool, not from malloc: see UpListPool.

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <type_traits>
#include <vector>

namespace galm::mesh {

/// Blocks of 4-byte handles for the upward lists of one mesh, in the capacities 6, 14, 30,
/// ... (2^k - 2) that a list grows through. Why not malloc: a bulk build grows millions of
/// lists (an edge's to 6, a vertex's to 14 and 30), and on this machine that was a third of
/// the layer stage's serial time, in malloc's bookkeeping and in its heap's first touch on
/// one thread. Here a block is a bump of the newest slab or the head of its capacity's free
/// list; each slab is faulted in on all threads when made (prefault, common/Memory.h); and a
/// block has no header (malloc adds 8 bytes to each). Freed blocks are kept for lists of the
/// same capacity; the slabs go with the pool. Not thread-safe: a mesh is changed by one
/// thread at a time.
class UpListPool {
 public:
  UpListPool() = default;
  UpListPool(const UpListPool&) = delete;
  UpListPool& operator=(const UpListPool&) = delete;
  /// Takes o's slabs and free blocks; o is left empty.
  UpListPool(UpListPool&& o) noexcept { *this = std::move(o); }
  /// Frees this pool's slabs and takes o's; o is left empty.
  UpListPool& operator=(UpListPool&& o) noexcept;

  /// A block of `capacity` handles (a capacity of the sequence 6, 14, 30, ...), uninitialised.
  uint32_t* allocate(uint32_t capacity) {
    uint32_t*& head = free_[classOf(capacity)];
    if (head) {
      uint32_t* block = head;
      std::memcpy(&head, block, sizeof head);
      return block;
    }
    if (left_ < capacity) addSlab(capacity);
    uint32_t* block = next_;
    next_ += capacity;
    left_ -= capacity;
    return block;
  }
  /// Returns a block that allocate(capacity) gave.
  void free(uint32_t* block, uint32_t capacity) {
    uint32_t*& head = free_[classOf(capacity)];
    std::memcpy(block, &head, sizeof head);  // the free list runs through the blocks' first bytes
    head = block;
  }
  /// Bytes of the slabs held (in use, free or not yet handed out).
  size_t bytes() const { return held_ * sizeof(uint32_t); }

 private:
  // Capacity 2^(k+3) - 2 is class k.
  static int classOf(uint32_t capacity) { return int(std::bit_width(capacity + 2)) - 4; }
  // A new newest slab with room for at least `capacity` handles (the old one's rest unused).
  void addSlab(uint32_t capacity);
  std::vector<std::unique_ptr<uint32_t[]>> slabs_;
  uint32_t* next_ = nullptr;  // the newest slab's first block not yet handed out
  size_t left_ = 0;           // handles left in the newest slab after next_
  size_t held_ = 0;           // handles in all slabs
  std::array<uint32_t*, 27> free_{};  // per class, the last freed block (up to 2^29 handles)
};

/// A short list of packed 4-byte handles, in insertion order (erase keeps the others' order).
/// Its heap block, if any, belongs to a pool that the owner passes to the calls that grow
/// or free it; copying a list copies the reference to the block, not the block (the owner
/// gives a copy its own block: Mesh's copy constructor, with adopt).
class UpList {
 public:
  /// Number of handles.
  uint32_t size() const { return size_; }
  /// True without handles.
  bool empty() const { return size_ == 0; }
  /// The handles, contiguous.
  const uint32_t* data() const { return onHeap() ? s_.heap : s_.local; }

  /// Appends a handle, moving to a larger block of `pool` when full.
  void push_back(uint32_t h, UpListPool& pool) {
    if (size_ == cap_) grow(pool);
    mutableData()[size_++] = h;
  }
  /// Removes the first occurrence of h, keeping the others' order; false if absent.
  bool erase(uint32_t h) {
    uint32_t* d = mutableData();
    uint32_t* it = std::find(d, d + size_, h);
    if (it == d + size_) return false;
    std::copy(it + 1, d + size_, it);
    --size_;
    return true;
  }
  /// Returns the heap block, if any, to `pool` and empties the list.
  void release(UpListPool& pool) {
    if (onHeap()) pool.free(s_.heap, cap_);
    s_.heap = nullptr;
    size_ = 0;
    cap_ = kInline;
  }
  /// Gives the list a block of `pool` with the handles of the block it shares (a copy's).
  void adopt(UpListPool& pool) {
    if (!onHeap()) return;
    uint32_t* heap = pool.allocate(cap_);
    std::copy(s_.heap, s_.heap + size_, heap);
    s_.heap = heap;
  }

 private:
  static constexpr uint32_t kInline = 2;
  bool onHeap() const { return cap_ > kInline; }
  uint32_t* mutableData() { return onHeap() ? s_.heap : s_.local; }
  // Capacities 6, 14, 30, ...: an edge's five or six faces take one block of 24 bytes.
  void grow(UpListPool& pool) {
    const uint32_t cap = 2 * cap_ + 2;
    uint32_t* heap = pool.allocate(cap);
    std::copy(data(), data() + size_, heap);
    if (onHeap()) pool.free(s_.heap, cap_);
    s_.heap = heap;
    cap_ = cap;
  }
  union Storage {
    uint32_t* heap;
    uint32_t local[kInline];
  } s_{nullptr};
  uint32_t size_ = 0;
  uint32_t cap_ = kInline;
};

static_assert(sizeof(UpList) == 16, "an upward list is 16 bytes");
static_assert(std::is_trivially_copyable_v<UpList>, "the stores move upward lists as bytes");

}  // namespace galm::mesh
