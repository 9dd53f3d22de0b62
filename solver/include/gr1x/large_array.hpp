// Storage for the graph's big arrays (and the engines' bit sets).
//
// On these machines a page fault is expensive (a virtual machine: each 4 KiB
// fault costs microseconds) and random access over hundreds of megabytes
// misses the TLB: engine-design.md §4 measures 1.7–2.4× from huge pages on
// random access, and enumeration spent a quarter of its time in page faults
// of its growing arrays. So allocations of at least 2 MiB are aligned to
// 2 MiB and advised as huge pages (transparent huge pages in `madvise` mode,
// Debian's default); smaller ones come from malloc as usual.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#include <sys/mman.h>

namespace gr1x {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;

  HugePageAllocator() noexcept = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    void* p = nullptr;
    if (bytes >= kHugePage) {
      const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
      p = std::aligned_alloc(kHugePage, rounded);
      if (p) madvise(p, rounded, MADV_HUGEPAGE);
    } else {
      p = std::malloc(bytes ? bytes : 1);
    }
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

// A std::vector whose big buffers sit on huge pages.
template <class T>
using LargeArray = std::vector<T, HugePageAllocator<T>>;

}  // namespace gr1x
