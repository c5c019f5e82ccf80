// Private: an allocator for large arrays (a mesh pass's per-corner tables, images' texels). First
// touching fresh memory costs a page fault per 4 KiB page, and on a VM that is a large share of
// a pass that streams a few hundred megabytes once. Blocks of 2 MiB or more are aligned to
// 2 MiB and offered to the kernel as transparent huge pages (madvise; Linux only, and only a
// hint: where THP is off it changes nothing).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace dgtex::detail {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t(2) << 20;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_alloc();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHuge) {
      if (void* p = std::malloc(bytes == 0 ? 1 : bytes)) return static_cast<T*>(p);
      throw std::bad_alloc();
    }
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept {
    std::free(p);
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
};

/// A std::vector whose large buffers are huge-page candidates.
template <class T>
using LargeVector = std::vector<T, HugePageAllocator<T>>;

/// Reserves n elements for the empty `v` and offers the buffer's whole 2 MiB extents to the
/// kernel as transparent huge pages before anything touches them: for a std::vector whose type
/// an API fixes (Image::texels), where LargeVector cannot stand in. A hint, as above.
template <class T>
void reserve_huge_pages(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = HugePageAllocator<T>::kHuge;
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t lo = (begin + huge - 1) / huge * huge,
                       hi = (begin + n * sizeof(T)) / huge * huge;
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#endif
}

}  // namespace dgtex::detail
