#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "gr1x/large_array.hpp"

namespace gr1x {
namespace {

using detail::LargeBuffer;

bool aligned(const void* p, std::size_t to) { return reinterpret_cast<std::uintptr_t>(p) % to == 0; }

// An array grown element by element leaves malloc at kPagedFrom for a page
// mapping of its own (page-aligned, where malloc's chunks are not), which
// grows by mremap, and past kHugePage lands on a 2 MiB-aligned mapping:
// every growth from there keeps the elements written.
TEST(LargeArray, GrowingPastMallocSizesMovesToMappingsAndKeepsItsElements) {
  const std::size_t previous = keep_released_buffers(0);
  LargeArray<std::uint32_t> a;
  const std::uint32_t* last = nullptr;
  std::size_t paged_growths = 0, huge_growths = 0;
  const std::size_t n = 3 * LargeBuffer::kHugePage / sizeof(std::uint32_t);
  for (std::uint32_t i = 0; i < n; ++i) {
    a.push_back(i * 7);
    if (a.data() == last) continue;
    last = a.data();
    const std::size_t bytes = a.capacity() * sizeof(std::uint32_t);
    if (bytes >= LargeBuffer::kHugePage) {
      EXPECT_TRUE(aligned(a.data(), LargeBuffer::kHugePage)) << bytes;
      ++huge_growths;
    } else if (bytes >= LargeBuffer::kPagedFrom) {
      EXPECT_TRUE(aligned(a.data(), LargeBuffer::kPage)) << bytes;
      ++paged_growths;
    }
    for (std::uint32_t j = 0; j <= i; ++j) ASSERT_EQ(a[j], j * 7) << "after growing to " << bytes << " bytes";
  }
  EXPECT_GE(paged_growths, 3u);
  EXPECT_GE(huge_growths, 1u);
  keep_released_buffers(previous);
}

// shrink_to_fit() gives up the room past size() and keeps the elements, in
// malloc, in a page mapping (to the next page) and in a huge one (to the
// next 2 MiB); the array grows again from there.
TEST(LargeArray, ShrinkToFitKeepsTheElements) {
  const std::size_t previous = keep_released_buffers(0);
  for (const std::size_t n : {std::size_t{1000}, LargeBuffer::kPagedFrom / 2, 3 * LargeBuffer::kHugePage / 8}) {
    LargeArray<std::uint32_t> a;
    a.reserve(4 * n);
    for (std::uint32_t i = 0; i < n; ++i) a.push_back(i * 3);
    a.shrink_to_fit();
    const std::size_t bytes = n * sizeof(std::uint32_t);
    const std::size_t unit = bytes >= LargeBuffer::kHugePage   ? LargeBuffer::kHugePage
                             : 4 * bytes >= LargeBuffer::kPagedFrom ? LargeBuffer::kPage
                                                                     : 1;
    EXPECT_GE(a.capacity(), n);
    EXPECT_LE(a.capacity() * sizeof(std::uint32_t), (bytes + unit - 1) / unit * unit) << n;
    for (std::uint32_t i = 0; i < n; ++i) ASSERT_EQ(a[i], i * 3) << n;
    for (std::uint32_t i = 0; i < n; ++i) a.push_back(i);
    EXPECT_EQ(a[2 * n - 1], n - 1);
    EXPECT_EQ(a[n - 1], (n - 1) * 3);
  }
  LargeArray<std::uint32_t> empty;
  empty.shrink_to_fit();
  EXPECT_EQ(empty.capacity(), 0u);
  keep_released_buffers(previous);
}

// A paged buffer released as a mapping, whichever array ends up holding it
// (a free() of it would abort), and shrunk and grown again in place.
TEST(LargeArray, PagedBufferFollowsItsOwner) {
  const std::size_t elements = LargeBuffer::kPagedFrom / sizeof(std::uint64_t);
  LargeArray<std::uint64_t> paged;
  for (std::uint64_t i = 0; i < 2 * elements; ++i) paged.push_back(i);
  ASSERT_TRUE(aligned(paged.data(), LargeBuffer::kPage));
  LargeArray<std::uint64_t> small = {1, 2, 3};
  paged.swap(small);
  EXPECT_EQ(small.size(), 2 * elements);
  EXPECT_EQ(paged.size(), 3u);
  LargeArray<std::uint64_t> moved = std::move(small);
  EXPECT_EQ(moved[2 * elements - 1], 2 * elements - 1);
  moved.resize(5);
  moved.resize(elements, 9);
  EXPECT_EQ(moved[4], 4u);
  EXPECT_EQ(moved[elements - 1], 9u);
  LargeArray<std::uint32_t> recycled = std::move(moved).recycle_as<std::uint32_t>();
  recycled.resize(3 * elements, 5);
  EXPECT_EQ(recycled[3 * elements - 1], 5u);
  LargeArray<std::uint32_t> taker = {1};
  taker = std::move(recycled);
  EXPECT_EQ(taker.size(), 3 * elements);
  EXPECT_EQ(recycled.size(), 0u);
}


// populate_capacity() faults in the pages past size() (the graph builder's
// edges, while under 2 MiB), and leaves the elements as they were.
TEST(LargeArray, PopulatedCapacityIsResidentAndKeepsTheElements) {
  void* probe = mmap(nullptr, LargeBuffer::kPage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(probe, MAP_FAILED);
  const bool supported = madvise(probe, LargeBuffer::kPage, MADV_POPULATE_WRITE) == 0;
  munmap(probe, LargeBuffer::kPage);
  if (!supported) GTEST_SKIP() << "no MADV_POPULATE_WRITE";
  LargeArray<std::uint32_t> a;
  for (std::uint32_t i = 0; i < 100000; ++i) a.push_back(i);  // past kPagedFrom: a page mapping
  a.reserve(300000);  // 1.2 MB, still 4 KiB pages
  ASSERT_TRUE(aligned(a.data(), LargeBuffer::kPage));
  const auto last_page = [&] {
    const auto end = reinterpret_cast<std::uintptr_t>(a.data() + a.capacity());
    return reinterpret_cast<void*>((end - 1) / LargeBuffer::kPage * LargeBuffer::kPage);
  };
  unsigned char resident = 1;
  ASSERT_EQ(mincore(last_page(), LargeBuffer::kPage, &resident), 0);
  EXPECT_EQ(resident & 1, 0) << "untouched capacity already resident";
  a.populate_capacity();
  ASSERT_EQ(mincore(last_page(), LargeBuffer::kPage, &resident), 0);
  EXPECT_EQ(resident & 1, 1);
  ASSERT_EQ(a.size(), 100000u);
  for (std::uint32_t i = 0; i < 100000; ++i) ASSERT_EQ(a[i], i);
  a.resize_for_overwrite(300000);
  a[299999] = 7;
  EXPECT_EQ(a[299999], 7u);
}

// The [heap] ranges of /proc/self/maps (the break's mapping, split where
// advice differs).
std::vector<std::pair<std::uintptr_t, std::uintptr_t>> heap_ranges() {
  std::vector<std::pair<std::uintptr_t, std::uintptr_t>> ranges;
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    if (line.find("[heap]") == std::string::npos) continue;
    std::uintptr_t from = 0, to = 0;
    char dash = 0;
    std::istringstream(line) >> std::hex >> from >> dash >> to;
    ranges.emplace_back(from, to);
  }
  return ranges;
}

bool in_heap(const void* p) {
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  for (const auto& [from, to] : heap_ranges())
    if (at >= from && at < to) return true;
  return false;
}

// What place_heap_on_huge_pages() changes is process-wide, so it runs in a
// child: exit 0 when every check holds, 3 when it does not apply here.
int huge_heap_checks() {
  if (!place_heap_on_huge_pages()) return 3;
  if (place_heap_on_huge_pages()) return std::fputs("applied twice\n", stderr), 1;
  // Below kHugePage an array stays in the (huge) heap as it grows, where it
  // would otherwise move to a 4 KiB mapping of its own at kPagedFrom; past
  // it, on an aligned huge mapping as before. The elements survive each move.
  LargeArray<std::uint32_t> a;
  std::size_t last = 0, heap_growths = 0;
  const std::size_t n = 3 * LargeBuffer::kHugePage / sizeof(std::uint32_t);
  for (std::uint32_t i = 0; i < n; ++i) {
    a.push_back(i * 5);
    if (a.capacity() == last) continue;
    last = a.capacity();
    const std::size_t bytes = a.capacity() * sizeof(std::uint32_t);
    if (bytes < LargeBuffer::kHugePage) {
      if (!in_heap(a.data())) return std::fprintf(stderr, "%zu bytes outside the heap\n", bytes), 1;
      heap_growths += bytes >= LargeBuffer::kPagedFrom;
    } else if (!aligned(a.data(), LargeBuffer::kHugePage)) {
      return std::fprintf(stderr, "%zu bytes not on a huge mapping\n", bytes), 1;
    }
    for (std::uint32_t j = 0; j <= i; ++j)
      if (a[j] != j * 5) return std::fprintf(stderr, "element %u lost at %zu bytes\n", j, bytes), 1;
  }
  if (heap_growths < 3) return std::fprintf(stderr, "%zu growths in the heap past kPagedFrom\n", heap_growths), 1;
  // Blocks up to 32 MiB come from the heap, not from mappings of their own.
  void* volatile block = std::malloc(std::size_t{8} << 20);
  if (!in_heap(block)) return std::fputs("an 8 MiB block outside the heap\n", stderr), 1;
  std::free(block);
  a.shrink_to_fit();
  LargeArray<std::uint32_t> b(a.begin(), a.begin() + 1000);
  b.shrink_to_fit();
  if (!in_heap(b.data()) || b[999] != 999 * 5) return std::fputs("a shrunk copy lost\n", stderr), 1;
  return 0;
}

TEST(LargeArray, OnAHugeHeapSmallArraysStayInTheHeap) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) std::_Exit(huge_heap_checks());
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 3) GTEST_SKIP() << "the heap cannot be put on huge pages here";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "see the child's message above";
}

}  // namespace
}  // namespace gr1x
