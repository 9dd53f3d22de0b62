// Storage for the graph's big arrays and the engines' bit sets.
//
// Measured here (a virtual machine): memory a process touches for the first
// time costs about 1.5 ms per MiB (the host backs it lazily, and the guest
// zeroes it), several times the cost of writing it. Growing a std::vector by
// doubling touches the old buffers and the new ones: about twice the final
// size. So a LargeArray
//   * grows big buffers with mremap, which moves the pages already written
//     instead of copying them into fresh memory: the memory touched is the
//     final size;
//   * keeps big buffers 2 MiB-aligned and advised as huge pages (transparent
//     huge pages in `madvise` mode, Debian's default): 512× fewer faults, and
//     1.7–2.4× faster random access, fewer TLB misses (docs/design.md §10),
//     unless the process turns that off (advise_huge_pages);
//   * keeps small ones in malloc, until one grows to kPagedFrom (unless the
//     heap is on huge pages, place_heap_on_huge_pages below): it then
//     moves to a mapping of its own, of 4 KiB pages ("paged", not advised
//     huge: a 2 MiB page would be zeroed whole for a 100 KiB array), which
//     grows by mremap as well, and past kHugePage moves to an aligned huge
//     mapping by mremap too. Growing in malloc copied the edge array at
//     every doubling (glibc's realloc of a heap chunk) and once more into
//     the first huge mapping: 1.8 M of example_outermost's 51.5 M
//     instructions of enumeration (callgrind).
// The interface is the subset of std::vector that the graph needs, for
// trivially copyable element types.
//
// borrow() makes a read-only view of another array's buffer (local
// re-solving shares a game's structure between two GameGraphs, resolve.hpp):
// the view does not free the buffer, the owner must outlive it (the graph
// holds it, GameGraph::storage_owner), and a view that grows copies the
// elements into a buffer of its own first. A view must not be written
// through operator[] or data().
#pragma once

#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <iterator>
#include <new>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace gr1x {

namespace detail {
// Byte buffers: malloc below kHugePage, page-aligned huge-page mappings
// above, and "paged" mappings below kHugePage for buffers grown there from
// malloc (a flag the owner keeps: `paged`).
struct LargeBuffer {
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;
  static constexpr std::size_t kPage = std::size_t{4} << 10;
  static constexpr std::size_t kPagedFrom = std::size_t{64} << 10;
  // Never paged.
  static void* allocate(std::size_t bytes, std::size_t& capacity_bytes);
  // Grows (or shrinks) p from `used` valid bytes to room for `bytes`;
  // the first `used` bytes are kept. Updates `paged`.
  static void* reallocate(void* p, std::size_t capacity_bytes, bool& paged, std::size_t used, std::size_t bytes,
                          std::size_t& new_capacity_bytes);
  static void release(void* p, std::size_t capacity_bytes, bool paged) noexcept;
  // Faults in the whole pages of [p, p + bytes) at once (one system call,
  // not a fault per page as they are first written); nothing when the
  // kernel cannot.
  static void populate(void* p, std::size_t bytes) noexcept;
  // What the pool of released buffers holds now (keep_released_buffers).
  static std::size_t pooled_bytes();
  static std::size_t pooled_ranges();
};
}  // namespace detail

// Released big buffers (from kHugePage up) stay mapped, up to `max_bytes`
// in all, and serve the next big allocations and growths, instead of being
// unmapped; 0 (the default) unmaps them at once, and lowering the limit
// unmaps what is above it. Returns the previous limit. Process-wide. For a
// process that frees games and builds new ones of about their size (the
// executor's re-solves): memory unmapped here is reported free to the host
// about 2 s later and then costs its first touch again, 1.4–1.8 ms per MiB
// (docs/design.md §10). The cost is that the pooled memory stays resident.
// A reused buffer holds old contents: LargeArray's resize() fills what it
// adds, and resize_for_overwrite() callers write every element.
std::size_t keep_released_buffers(std::size_t max_bytes);

// Whether new big buffers are advised as huge pages; on by default.
// Returns the previous setting. Process-wide; buffers mapped before keep
// their pages. Huge pages mean fewer faults and TLB misses, and are cheap
// to fault where the host still backs the memory (a process started right
// after another that freed as much); but on a VM whose guest reports free
// memory to the host (virtio-balloon free page reporting, as on the
// development machines) a huge page the host must back again costs
// several times its 4 KiB pages, so a process that builds games of
// hundreds of MiB fresh may be faster with them off (docs/design.md §10;
// the resolve bench's `--small-pages`).
bool advise_huge_pages(bool on);

// Puts the rest of the process's malloc heap on transparent huge pages, for
// an executable that builds games: call it first thing in main(), before
// other threads start. Measured on the development VMs (docs/design.md §10):
// the first touch of a 4 KiB page costs about 8 µs there, of a 2 MiB huge
// page 90–150 µs, so a spec that touches 1 MiB of heap while it enumerates
// pays 2 ms in faults on 4 KiB pages and 0.1–0.3 ms on huge ones. What it
// sets, with glibc's mallopt: the heap grows in steps of 256 MiB of address
// space from a 2 MiB boundary, advised huge (untouched address space costs
// nothing); blocks up to 32 MiB come from the heap instead of mappings of
// their own; freed memory stays mapped (no trim), for the next game; all
// threads share the main arena (a thread's own arena would be on 4 KiB
// pages); and LargeArrays below kHugePage stay in malloc as they grow,
// instead of moving to 4 KiB mappings of their own. The cost: memory is
// resident in 2 MiB steps, and freed memory is not given back to the
// system before the process ends. Returns false, the heap left on 4 KiB
// pages, where it cannot apply (not glibc, a sanitizer's allocator,
// transparent huge pages off, advise_huge_pages(false) called before, or the
// heap's break cannot grow); calling it again changes nothing.
bool place_heap_on_huge_pages();

template <class T>
class LargeArray {
  static_assert(std::is_trivially_copyable_v<T>, "LargeArray holds trivially copyable values");

 public:
  using value_type = T;
  using size_type = std::size_t;
  using iterator = T*;
  using const_iterator = const T*;
  using reference = T&;
  using const_reference = const T&;

  LargeArray() noexcept = default;
  explicit LargeArray(std::size_t n) { assign(n, T{}); }
  LargeArray(std::size_t n, const T& value) { assign(n, value); }
  LargeArray(std::initializer_list<T> values) { insert(end(), values.begin(), values.end()); }
  template <class It, class = typename std::iterator_traits<It>::iterator_category>
  LargeArray(It first, It last) { insert(end(), first, last); }
  LargeArray(const LargeArray& o) { insert(end(), o.begin(), o.end()); }
  LargeArray(LargeArray&& o) noexcept
      : data_(std::exchange(o.data_, nullptr)),
        size_(std::exchange(o.size_, 0)),
        cap_(std::exchange(o.cap_, 0)),
        borrowed_(std::exchange(o.borrowed_, false)),
        paged_(std::exchange(o.paged_, false)) {}
  // A view of o's elements (see the top of this file).
  static LargeArray borrow(const LargeArray& o) noexcept {
    LargeArray view;
    view.data_ = const_cast<T*>(o.data_);
    view.size_ = view.cap_ = o.size_;
    view.borrowed_ = o.data_ != nullptr;
    return view;
  }
  bool borrowed() const noexcept { return borrowed_; }
  LargeArray& operator=(const LargeArray& o) {
    if (this != &o) {
      clear();
      insert(end(), o.begin(), o.end());
    }
    return *this;
  }
  LargeArray& operator=(LargeArray&& o) noexcept {
    if (this != &o) {
      if (!borrowed_) detail::LargeBuffer::release(data_, cap_ * sizeof(T), paged_);
      data_ = std::exchange(o.data_, nullptr);
      size_ = std::exchange(o.size_, 0);
      cap_ = std::exchange(o.cap_, 0);
      borrowed_ = std::exchange(o.borrowed_, false);
      paged_ = std::exchange(o.paged_, false);
    }
    return *this;
  }
  ~LargeArray() {
    if (!borrowed_) detail::LargeBuffer::release(data_, cap_ * sizeof(T), paged_);
  }

  T* data() noexcept { return data_; }
  const T* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  // 0 for a view: it holds no memory of its own.
  std::size_t capacity() const noexcept { return borrowed_ ? 0 : cap_; }
  bool empty() const noexcept { return size_ == 0; }
  T& operator[](std::size_t i) noexcept { return data_[i]; }
  const T& operator[](std::size_t i) const noexcept { return data_[i]; }
  T& front() noexcept { return data_[0]; }
  const T& front() const noexcept { return data_[0]; }
  T& back() noexcept { return data_[size_ - 1]; }
  const T& back() const noexcept { return data_[size_ - 1]; }
  T* begin() noexcept { return data_; }
  T* end() noexcept { return data_ + size_; }
  const T* begin() const noexcept { return data_; }
  const T* end() const noexcept { return data_ + size_; }

  void reserve(std::size_t n) {
    if (n > cap_) reallocate(n);
  }
  // Gives up the capacity past size() (below kHugePage in place, by realloc
  // or mremap; above, to the next 2 MiB); a view holds none.
  void shrink_to_fit() {
    if (!borrowed_ && data_ && cap_ > size_) reallocate(size_ ? size_ : 1);
  }
  // The capacity past size() faulted in now, for an array about to be
  // written there (see LargeBuffer::populate); a view's is not.
  void populate_capacity() noexcept {
    if (!borrowed_ && cap_ > size_) detail::LargeBuffer::populate(data_ + size_, (cap_ - size_) * sizeof(T));
  }
  void clear() noexcept {
    if (borrowed_) {  // a view that is cleared lets go of the owner's buffer
      data_ = nullptr;
      cap_ = 0;
      borrowed_ = false;
    }
    size_ = 0;
  }
  void push_back(const T& v) {
    if (size_ == cap_ || borrowed_) grow_for(size_ + 1);
    data_[size_++] = v;
  }
  void pop_back() noexcept { --size_; }
  void resize(std::size_t n) { resize(n, T{}); }
  // Size n without writing the new elements, for an array its caller then
  // fills completely (in parallel: the first touch of its memory, see
  // above, is then shared by the threads that write it, where resize()
  // would fault it all in on the calling thread first).
  void resize_for_overwrite(std::size_t n) {
    if (n > cap_ || (borrowed_ && n > size_)) grow_for(n);
    size_ = n;
  }
  void resize(std::size_t n, const T& value) {
    if (n > cap_ || (borrowed_ && n > size_)) grow_for(n);
    if (n > size_) std::fill(data_ + size_, data_ + n, value);
    size_ = n;
  }
  void assign(std::size_t n, const T& value) {
    clear();
    resize(n, value);
  }
  template <class It>
  void assign(It first, It last) {
    clear();
    insert(end(), first, last);
  }
  // Appends [first, last); only at the end.
  template <class It>
  T* insert(const T* at, It first, It last) {
    const std::size_t offset = static_cast<std::size_t>(at - data_);
    const auto n = static_cast<std::size_t>(std::distance(first, last));
    if (offset != size_) throw std::logic_error("LargeArray::insert: only at the end");
    if (size_ + n > cap_ || (borrowed_ && n)) grow_for(size_ + n);
    std::copy(first, last, data_ + size_);
    size_ += n;
    return data_ + offset;
  }
  // An empty array of U on this array's buffer, which this array gives up:
  // memory already written is not written for the first time again (see
  // above) when a temporary array's buffer goes on to hold a result.
  template <class U>
  LargeArray<U> recycle_as() && {
    LargeArray<U> out;
    if (borrowed_) {  // not ours to give
      clear();
      return out;
    }
    out.data_ = reinterpret_cast<U*>(data_);
    out.cap_ = cap_ * sizeof(T) / sizeof(U);
    out.paged_ = std::exchange(paged_, false);
    data_ = nullptr;
    size_ = cap_ = 0;
    return out;
  }

  void swap(LargeArray& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    std::swap(cap_, o.cap_);
    std::swap(borrowed_, o.borrowed_);
    std::swap(paged_, o.paged_);
  }

  friend bool operator==(const LargeArray& a, const LargeArray& b) {
    return a.size_ == b.size_ && std::equal(a.begin(), a.end(), b.begin());
  }

 private:
  void grow_for(std::size_t n) { reallocate(std::max({n, cap_ * 2, std::size_t{16}})); }
  void reallocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    std::size_t bytes = 0;
    if (borrowed_) {  // copy on grow: the owner's buffer is not ours to move
      T* own = static_cast<T*>(detail::LargeBuffer::allocate(n * sizeof(T), bytes));
      std::copy(data_, data_ + std::min(size_, n), own);
      data_ = own;
      cap_ = bytes / sizeof(T);
      borrowed_ = false;
      return;
    }
    data_ = static_cast<T*>(detail::LargeBuffer::reallocate(data_, cap_ * sizeof(T), paged_, size_ * sizeof(T),
                                                            n * sizeof(T), bytes));
    cap_ = bytes / sizeof(T);
  }

  template <class>
  friend class LargeArray;

  T* data_ = nullptr;
  std::size_t size_ = 0, cap_ = 0;
  bool borrowed_ = false;  // a view of another array's buffer (borrow())
  bool paged_ = false;     // see LargeBuffer
};

}  // namespace gr1x
