#pragma once
/// \file UpList.h
/// The upward adjacency of one mesh entity: up to two handles inline (a face's two regions,
/// the common case by far), more on the heap. Same size as a std::vector, without a heap
/// block for every face: that is most of the mesh database's memory per tet.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <span>

namespace galm::mesh {

/// A short list of handles, in insertion order (erase keeps the order of the rest).
template <class Handle>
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
  size_t size() const { return size_; }
  /// True without handles.
  bool empty() const { return size_ == 0; }
  /// The handles, contiguous.
  const Handle* data() const { return onHeap() ? s_.heap : s_.local; }
  /// The handles as a span.
  std::span<const Handle> span() const { return {data(), size_}; }

  /// Appends a handle.
  void push_back(Handle h) {
    if (size_ == cap_) grow();
    mutableData()[size_++] = h;
  }
  /// Removes the first occurrence of h, keeping the others' order; false if absent.
  bool erase(Handle h) {
    Handle* d = mutableData();
    Handle* it = std::find(d, d + size_, h);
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
  Handle* mutableData() { return onHeap() ? s_.heap : s_.local; }
  void grow() {
    const uint32_t cap = cap_ * 2;
    Handle* heap = new Handle[cap];
    std::copy(data(), data() + size_, heap);
    if (onHeap()) delete[] s_.heap;
    s_.heap = heap;
    cap_ = cap;
  }
  void assign(const UpList& o) {
    if (o.onHeap()) {
      s_.heap = new Handle[o.cap_];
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
    Handle* heap;
    Handle local[kInline];
    Storage() : heap(nullptr) {}
  } s_;
  uint32_t size_ = 0;
  uint32_t cap_ = kInline;
};

}  // namespace galm::mesh
