#pragma once
// A fixed-size array whose memory is allocated in pages on the first write into them.
//
// The yaw-aware A* keeps a best cost and a parent per (cell, yaw) of the map's box on its
// lattice: millions of states, of which a search touches a few per cent.
// Filling the whole array up front cost more than the search itself (a 16-expansion search
// spent 66 ms allocating); a page is filled only when a state in it is first written.
//
// Thread contract: thread-compatible.

#include <algorithm>
#include <cstddef>
#include <memory>
#include <vector>

namespace parallax::trajectory {

template <typename T, std::size_t kPageBits = 12>
class PagedArray {
 public:
  PagedArray() = default;
  /// `size` elements, all reading `initial` until written.
  PagedArray(std::size_t size, T initial) : size_(size), initial_(initial), pages_((size + kPageSize - 1) >> kPageBits) {}

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  T get(std::size_t i) const {
    const auto& page = pages_[i >> kPageBits];
    return page ? page[i & kPageMask] : initial_;
  }
  /// A writable element; allocates its page filled with the initial value.
  T& at(std::size_t i) {
    auto& page = pages_[i >> kPageBits];
    if (!page) {
      page = std::make_unique<T[]>(kPageSize);
      std::fill_n(page.get(), kPageSize, initial_);
    }
    return page[i & kPageMask];
  }
  std::size_t allocatedPages() const {
    std::size_t n = 0;
    for (const auto& p : pages_) n += p != nullptr;
    return n;
  }

 private:
  static constexpr std::size_t kPageSize = std::size_t(1) << kPageBits;
  static constexpr std::size_t kPageMask = kPageSize - 1;
  std::size_t size_ = 0;
  T initial_{};
  std::vector<std::unique_ptr<T[]>> pages_;
};

}  // namespace parallax::trajectory
