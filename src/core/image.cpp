#include "core/image.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>

namespace panomap {

void huge_pages(void* data, size_t bytes) {
  if (bytes < kLargeBlock) return;
#ifdef MADV_HUGEPAGE
  // The 2 MB-aligned inside of the block: there the kernel may map huge pages, one fault and
  // one TLB entry for 512 small pages (the stages walk whole pictures, often down columns).
  constexpr uintptr_t huge = uintptr_t(2) << 20;
  const uintptr_t begin = (uintptr_t(data) + huge - 1) / huge * huge;
  const uintptr_t end = (uintptr_t(data) + bytes) / huge * huge;
  if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

void prefault(void* data, size_t bytes) {
  if (bytes < kLargeBlock) return;
  huge_pages(data, bytes);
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
