#pragma once
/// \file UpList.h
/// The upward adjacency of one mesh entity, in 16 bytes: handles packed in 4 bytes each (the
/// topology in the top bits, the index below), up to two inline (a face's two regions, the
/// common case by far), more on the heap. The upward lists are most of the mesh database's
/// memory per tet, so their size is measured, not guessed: see the heap growth below.

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace galm::mesh {

/// A short list of packed 4-byte handles, in insertion order (erase keeps the others' order).
class UpList {
 public:
  UpList() = default;
  UpList(const UpList& o) { assign(o); }
  UpList(UpList&& o) noexcept { steal(o); }
  UpList& operator=(const UpList& o) {
    if (this != &o) release(), assign(o);
    return *this;
  }
  UpList& operator=(UpList&& o) noexcept {
    if (this != &o) release(), steal(o);
    return *this;
  }
  ~UpList() { release(); }

  /// Number of handles.
  uint32_t size() const { return size_; }
  /// True without handles.
  bool empty() const { return size_ == 0; }
  /// The handles, contiguous.
  const uint32_t* data() const { return onHeap() ? s_.heap : s_.local; }

  /// Appends a handle.
  void push_back(uint32_t h) {
    if (size_ == cap_) grow();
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
  /// Frees the heap block, if any, and empties the list.
  void release() {
    if (onHeap()) delete[] s_.heap;
    s_.heap = nullptr;
    size_ = 0;
    cap_ = kInline;
  }

 private:
  static constexpr uint32_t kInline = 2;
  bool onHeap() const { return cap_ > kInline; }
  uint32_t* mutableData() { return onHeap() ? s_.heap : s_.local; }
  // Capacities 6, 14, 30, ...: 4·cap bytes fill a malloc chunk of 32, 64, 128, ... bytes
  // exactly (glibc adds an 8-byte header), so an edge's five or six faces take 32 bytes.
  void grow() {
    const uint32_t cap = 2 * cap_ + 2;
    uint32_t* heap = new uint32_t[cap];
    std::copy(data(), data() + size_, heap);
    if (onHeap()) delete[] s_.heap;
    s_.heap = heap;
    cap_ = cap;
  }
  void assign(const UpList& o) {
    if (o.onHeap()) {
      s_.heap = new uint32_t[o.cap_];
      std::copy(o.s_.heap, o.s_.heap + o.size_, s_.heap);
    } else {
      std::copy(o.s_.local, o.s_.local + o.size_, s_.local);
    }
    size_ = o.size_;
    cap_ = o.cap_;
  }
  void steal(UpList& o) {
    if (o.onHeap()) s_.heap = o.s_.heap;
    else std::copy(o.s_.local, o.s_.local + o.size_, s_.local);
    size_ = o.size_;
    cap_ = o.cap_;
    o.s_.heap = nullptr;
    o.size_ = 0;
    o.cap_ = kInline;
  }
  union Storage {
    uint32_t* heap;
    uint32_t local[kInline];
    Storage() : heap(nullptr) {}
  } s_;
  uint32_t size_ = 0;
  uint32_t cap_ = kInline;
};

static_assert(sizeof(UpList) == 16, "an upward list is 16 bytes");

}  // namespace galm::mesh
