#include "core/image.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>

namespace panomap {

void prefault(void* data, size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  static const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE));
  const uintptr_t begin = (uintptr_t(data) + page - 1) / page * page;
  const uintptr_t end = (uintptr_t(data) + bytes) / page * page;
  if (end <= begin) return;
  // In pieces of at least 4 MB (split on page boundaries) over the threads. Where the kernel
  // lacks it, the pages fault in later as before.
  const size_t pages = size_t((end - begin) / page);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pages, size_t((4 << 20) / page)),
                    [&](const tbb::blocked_range<size_t>& r) {
                      (void)madvise(reinterpret_cast<void*>(begin + r.begin() * page),
                                    r.size() * page, MADV_POPULATE_WRITE);
                    });
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace panomap

namespace panomap {

namespace {
constexpr size_t kHuge = size_t(2) << 20;
size_t rounded(size_t bytes) {
  return (bytes + kHuge - 1) / kHuge * kHuge;
}
}  // namespace

void* huge_pages(size_t bytes) {
  // Over-map by one huge page and trim to a 2 MB-aligned start, so every 2 MB of the buffer
  // can be one huge page.
  const size_t size = rounded(bytes), mapped = size + kHuge;
  void* raw = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const uintptr_t start = uintptr_t(raw), aligned = (start + kHuge - 1) / kHuge * kHuge;
  if (aligned > start) munmap(raw, aligned - start);
  if (const uintptr_t end = start + mapped; end > aligned + size)
    munmap(reinterpret_cast<void*>(aligned + size), end - (aligned + size));
  void* p = reinterpret_cast<void*>(aligned);
#ifdef MADV_HUGEPAGE
  madvise(p, size, MADV_HUGEPAGE);  // advice only: without it the pages are plain 4 KB ones
#endif
  return p;
}

void free_huge_pages(void* p, size_t bytes) noexcept {
  if (p) munmap(p, rounded(bytes));
}

}  // namespace panomap
