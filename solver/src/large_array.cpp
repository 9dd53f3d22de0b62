#include "gr1x/large_array.hpp"

#include <sys/mman.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <new>
#include <string>

namespace gr1x::detail {

namespace {
constexpr std::size_t kHuge = LargeBuffer::kHugePage;
std::size_t round_up(std::size_t bytes) { return (bytes + kHuge - 1) / kHuge * kHuge; }

std::atomic<bool> huge_pages_on{true};
// Set by place_heap_on_huge_pages(): buffers below kHuge then stay in malloc.
std::atomic<bool> heap_on_huge_pages{false};

void advise_huge(void* p, std::size_t bytes) {
  if (huge_pages_on.load(std::memory_order_relaxed)) madvise(p, bytes, MADV_HUGEPAGE);
}

std::size_t round_up_page(std::size_t bytes) {
  constexpr std::size_t page = LargeBuffer::kPage;
  return (bytes + page - 1) / page * page;
}

// Moves the pages of mapping [p, p + capacity_bytes) to a new 2 MiB-aligned
// place of `bytes` (a multiple of kHuge) advised huge: it reserves the
// place, then mremaps over it. No copy, and nothing of the old range is
// touched again. nullptr when mremap fails (the range is not one mapping).
void* move_aligned(void* p, std::size_t capacity_bytes, std::size_t bytes) {
  void* target = mmap(nullptr, bytes + kHuge, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (target == MAP_FAILED) throw std::bad_alloc();
  const auto at = reinterpret_cast<std::uintptr_t>(target);
  const std::uintptr_t aligned = (at + kHuge - 1) / kHuge * kHuge;
  void* q = mremap(p, capacity_bytes, bytes, MREMAP_MAYMOVE | MREMAP_FIXED, reinterpret_cast<void*>(aligned));
  if (q == MAP_FAILED) {
    munmap(target, bytes + kHuge);
    return nullptr;
  }
  // What mremap did not cover of the reservation goes back.
  if (aligned > at) munmap(target, aligned - at);
  const std::uintptr_t tail = at + bytes + kHuge - (aligned + bytes);
  if (tail) munmap(reinterpret_cast<void*>(aligned + bytes), tail);
  advise_huge(q, bytes);
  return q;
}

// A 2 MiB-aligned anonymous mapping of `bytes` (a multiple of kHuge).
void* map_aligned(std::size_t bytes) {
  void* raw = mmap(nullptr, bytes + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const auto at = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (at + kHuge - 1) / kHuge * kHuge;
  if (aligned > at) munmap(raw, aligned - at);
  const std::uintptr_t tail = at + bytes + kHuge - (aligned + bytes);
  if (tail) munmap(reinterpret_cast<void*>(aligned + bytes), tail);
  void* p = reinterpret_cast<void*>(aligned);
  advise_huge(p, bytes);
  return p;
}

// Released big buffers kept mapped, for the next big allocations, when a
// caller opts in (keep_released_buffers). On this VM memory a process
// unmaps is reported free to the host about 2 s later, and touching it
// again then costs 1.4–1.8 ms per MiB, where a buffer kept mapped costs
// nothing to reuse (docs/design.md §10). The ranges are kept by address
// and coalesced, so that a game's arrays released one by one serve the
// next game's, whatever their sizes; every range starts and ends on a
// 2 MiB boundary, so its pages stay huge.
class Pool {
 public:
  std::size_t set_limit(std::size_t bytes) {
    const std::lock_guard lock(mutex_);
    const std::size_t before = limit_;
    limit_ = bytes;
    while (held_ > limit_) {  // the largest ranges first: fewest unmaps
      auto largest = free_.begin();
      for (auto it = free_.begin(); it != free_.end(); ++it)
        if (it->second > largest->second) largest = it;
      munmap(largest->first, largest->second);
      held_ -= largest->second;
      free_.erase(largest);
    }
    return before;
  }
  std::size_t held() {
    const std::lock_guard lock(mutex_);
    return held_;
  }
  std::size_t ranges() {
    const std::lock_guard lock(mutex_);
    return free_.size();
  }
  // The head of the smallest pooled range that holds `bytes`, the rest left
  // pooled; else, with `or_smaller`, the largest range, its size in `size`
  // (the caller grows it); else nullptr.
  void* take(std::size_t bytes, bool or_smaller, std::size_t& size) {
    const std::lock_guard lock(mutex_);
    auto fit = free_.end(), below = free_.end();
    for (auto it = free_.begin(); it != free_.end(); ++it) {
      if (it->second >= bytes) {
        if (fit == free_.end() || it->second < fit->second) fit = it;
      } else if (below == free_.end() || it->second > below->second) {
        below = it;
      }
    }
    const auto it = fit != free_.end() ? fit : or_smaller ? below : free_.end();
    if (it == free_.end()) return nullptr;
    return take_head(it, std::min(bytes, it->second), size);
  }
  // [at, at + bytes) when the pool holds it as the head of a range: growing
  // a buffer into the range that follows it needs no system call.
  bool take_at(char* at, std::size_t bytes) {
    const std::lock_guard lock(mutex_);
    const auto it = free_.find(at);
    if (it == free_.end() || it->second < bytes) return false;
    std::size_t size = 0;
    take_head(it, bytes, size);
    return true;
  }
  // Keeps [p, p + bytes); false when the pool is off or full.
  bool give(void* p, std::size_t bytes) noexcept {
    const std::lock_guard lock(mutex_);
    if (held_ + bytes > limit_) return false;
    auto* at = static_cast<char*>(p);
    try {
      auto next = free_.lower_bound(at);
      if (next != free_.end() && next->first == at + bytes) {  // joins the range after it
        bytes += next->second;
        held_ -= next->second;
        next = free_.erase(next);
      }
      if (next != free_.begin()) {
        const auto before = std::prev(next);
        if (before->first + before->second == at) {  // and the one before it
          before->second += bytes;
          held_ += bytes;
          return true;
        }
      }
      free_.emplace_hint(next, at, bytes);
    } catch (...) {
      return false;
    }
    held_ += bytes;
    return true;
  }

 private:
  void* take_head(std::map<char*, std::size_t>::iterator it, std::size_t bytes, std::size_t& size) {
    char* const p = it->first;
    const std::size_t n = it->second;
    free_.erase(it);
    if (n > bytes) free_.emplace(p + bytes, n - bytes);
    held_ -= bytes;
    size = bytes;
    return p;
  }
  std::mutex mutex_;
  std::map<char*, std::size_t> free_;  // start → size
  std::size_t held_ = 0, limit_ = 0;
};

// Never destroyed: arrays with static storage may be released after it.
Pool& pool() {
  static Pool* const instance = new Pool;
  return *instance;
}

// A buffer of `bytes` (a multiple of kHuge) from the pool, or nullptr.
void* from_pool(std::size_t bytes) {
  std::size_t size = 0;
  void* p = pool().take(bytes, true, size);
  if (!p || size == bytes) return p;
  std::size_t grown = 0;  // a smaller one: grown by mremap, its pages kept
  bool paged = false;
  try {
    return LargeBuffer::reallocate(p, size, paged, 0, bytes, grown);
  } catch (const std::bad_alloc&) {
    LargeBuffer::release(p, size, false);
    throw;
  }
}
}  // namespace

void LargeBuffer::populate(void* p, std::size_t bytes) noexcept {
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = (at + kPage - 1) / kPage * kPage, last = (at + bytes) / kPage * kPage;
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_POPULATE_WRITE);
}

std::size_t LargeBuffer::pooled_bytes() { return pool().held(); }
std::size_t LargeBuffer::pooled_ranges() { return pool().ranges(); }

void* LargeBuffer::allocate(std::size_t bytes, std::size_t& capacity_bytes) {
  if (bytes < kHuge) {
    void* p = std::malloc(bytes ? bytes : 1);
    if (!p) throw std::bad_alloc();
    capacity_bytes = bytes;
    return p;
  }
  capacity_bytes = round_up(bytes);
  if (void* p = from_pool(capacity_bytes)) return p;
  return map_aligned(capacity_bytes);
}

void* LargeBuffer::reallocate(void* p, std::size_t capacity_bytes, bool& paged, std::size_t used,
                              std::size_t bytes, std::size_t& new_capacity_bytes) {
  if (!p) {
    paged = false;
    return allocate(bytes, new_capacity_bytes);
  }
  if (paged) {
    if (bytes < kHuge) {
      const std::size_t rounded = std::max(round_up_page(bytes), kPage);
      void* q = rounded == capacity_bytes ? p : mremap(p, capacity_bytes, rounded, MREMAP_MAYMOVE);
      if (q == MAP_FAILED) throw std::bad_alloc();
      new_capacity_bytes = rounded;
      return q;
    }
    // Its pages moved to an aligned huge mapping: one mapping, so mremap
    // can move it whole.
    const std::size_t rounded = round_up(bytes);
    void* q = move_aligned(p, capacity_bytes, rounded);
    if (!q) throw std::bad_alloc();
    paged = false;
    new_capacity_bytes = rounded;
    return q;
  }
  if (capacity_bytes < kHuge) {
    if (bytes < kPagedFrom || (bytes < kHuge && (bytes <= capacity_bytes || heap_on_huge_pages.load(std::memory_order_relaxed)))) {
      void* q = std::realloc(p, bytes ? bytes : 1);
      if (!q) throw std::bad_alloc();
      new_capacity_bytes = bytes;
      return q;
    }
    // The last copy of a growing buffer: from here it grows by mremap.
    void* q = nullptr;
    if (bytes < kHuge) {
      new_capacity_bytes = round_up_page(bytes);
      q = mmap(nullptr, new_capacity_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
      if (q == MAP_FAILED) throw std::bad_alloc();
      paged = true;
    } else {
      q = allocate(bytes, new_capacity_bytes);
    }
    std::memcpy(q, p, used);
    std::free(p);
    return q;
  }
  const std::size_t rounded = round_up(bytes);
  if (rounded == capacity_bytes) {
    new_capacity_bytes = capacity_bytes;
    return p;
  }
  if (rounded > capacity_bytes && pool().take_at(static_cast<char*>(p) + capacity_bytes, rounded - capacity_bytes)) {
    new_capacity_bytes = rounded;
    return p;
  }
  // In place when the address space after the mapping is free (or to shrink).
  void* q = mremap(p, capacity_bytes, rounded, 0);
  if (q != MAP_FAILED) {
    advise_huge(q, rounded);
    new_capacity_bytes = rounded;
    return q;
  }
  q = move_aligned(p, capacity_bytes, rounded);
  if (!q) {
    // mremap moves one mapping only, and a buffer from the pool may span two
    // that were coalesced there: copy it, into a pooled range that holds it
    // when there is one (a copy costs less than fresh pages).
    std::size_t size = 0;
    q = pool().take(rounded, false, size);
    if (!q) q = map_aligned(rounded);
    std::memcpy(q, p, used);
    release(p, capacity_bytes, false);
  }
  new_capacity_bytes = rounded;
  return q;
}

void LargeBuffer::release(void* p, std::size_t capacity_bytes, bool paged) noexcept {
  if (!p) return;
  if (paged) munmap(p, capacity_bytes);
  else if (capacity_bytes < kHuge) std::free(p);
  else if (!pool().give(p, capacity_bytes)) munmap(p, capacity_bytes);
}

}  // namespace gr1x::detail

namespace gr1x {
std::size_t keep_released_buffers(std::size_t max_bytes) { return detail::pool().set_limit(max_bytes); }

bool advise_huge_pages(bool on) { return detail::huge_pages_on.exchange(on); }

// A sanitizer's allocator replaces glibc's: mallopt and the heap's break
// mean nothing to it.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define GR1X_FOREIGN_MALLOC 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define GR1X_FOREIGN_MALLOC 1
#endif
#endif

bool place_heap_on_huge_pages() {
#if defined(__GLIBC__) && !defined(GR1X_FOREIGN_MALLOC)
  using detail::LargeBuffer;
  static std::atomic<bool> tried{false};
  if (tried.exchange(true)) return false;
  if (const char* pages = std::getenv("GR1X_HUGE_PAGES"); pages && std::strcmp(pages, "0") == 0) {
    advise_huge_pages(false);
    return false;
  }
  if (!detail::huge_pages_on.load()) return false;
  {
    std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string text;
    if (!std::getline(mode, text) || text.find("[never]") != std::string::npos) return false;
  }
  constexpr std::size_t kHuge = LargeBuffer::kHugePage;
  constexpr int kStep = 256 << 20;
  if (!mallopt(M_MMAP_THRESHOLD, 32 << 20) || !mallopt(M_TRIM_THRESHOLD, 1 << 30) || !mallopt(M_TOP_PAD, kStep) ||
      !mallopt(M_ARENA_MAX, 1))
    return false;
  // The heap's top chunk runs to the break. A filler block from its start to
  // just below the next 2 MiB boundary past 2 MiB makes the heap grow by
  // kStep now, and leaves the top, where the next blocks come from, on that
  // boundary. The filler is never touched past its header (no memory), and
  // the header of the top after it lies below the boundary: a page touched
  // before the advice would keep its 2 MiB range on 4 KiB pages.
  const auto top_start = reinterpret_cast<std::uintptr_t>(sbrk(0)) - mallinfo2().keepcost;
  const std::uintptr_t boundary = (top_start + 2 * kHuge - 1) / kHuge * kHuge;
  static void* filler = nullptr;  // kept reachable: not a leak
  filler = std::malloc(boundary - top_start - 64);
  const auto brk_end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t last = brk_end / kHuge * kHuge;
  if (filler && reinterpret_cast<std::uintptr_t>(filler) <= top_start + 64 && last >= boundary + 2 * kHuge &&
      madvise(reinterpret_cast<void*>(boundary), last - boundary, MADV_HUGEPAGE) == 0) {
    detail::heap_on_huge_pages.store(true);
    return true;
  }
  // The break could not grow (a strict overcommit limit, say): glibc then
  // maps each growth instead, and asking kStep more every time would only
  // fail again.
  mallopt(M_TOP_PAD, 128 << 10);
  return false;
#else
  return false;
#endif
}

}  // namespace gr1x
