#include "core/image.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <vector>

namespace panomap {

namespace {

// AddressSanitizer keeps freed memory from reuse to catch use after free: blocks go straight
// back to it there.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kKeepBlocks = false;
#else
constexpr bool kKeepBlocks = true;
#endif

// The freed large blocks kept for reuse, oldest first; the bytes handed out (live) and the
// most ever held, live and kept together (the high-water mark).
struct KeptBlocks {
  struct Block {
    void* p;
    size_t bytes;
  };
  std::mutex m;
  std::vector<Block> kept;
  size_t live = 0, kept_bytes = 0, high = 0;
};
KeptBlocks& kept_blocks() {
  static auto* k = new KeptBlocks;  // never destroyed: rasters may outlive static destructors
  return *k;
}

}  // namespace

void* large_block(size_t bytes) {
  if (!kKeepBlocks) return std::calloc(1, bytes);
  KeptBlocks& k = kept_blocks();
  void* reused = nullptr;
  std::vector<KeptBlocks::Block> drop;
  {
    std::lock_guard lock(k.m);
    drop.reserve(k.kept.size());  // the one allocation here, before anything changes
    const auto same = std::find_if(k.kept.begin(), k.kept.end(),
                                   [&](const KeptBlocks::Block& b) { return b.bytes == bytes; });
    if (same != k.kept.end()) {
      reused = same->p;
      k.kept.erase(same);
      k.kept_bytes -= bytes;
    } else {
      // A fresh block: first free the oldest kept ones that would take the process past its
      // high-water mark (their pages are the system's again, and often this block's).
      size_t n = 0;
      while (n < k.kept.size() && k.live + k.kept_bytes + bytes > k.high) {
        k.kept_bytes -= k.kept[n].bytes;
        drop.push_back(k.kept[n++]);
      }
      k.kept.erase(k.kept.begin(), k.kept.begin() + long(n));
    }
    k.live += bytes;
    k.high = std::max(k.high, k.live + k.kept_bytes);
  }
  for (const KeptBlocks::Block& b : drop) std::free(b.p);
  if (!reused) {
    void* fresh = std::calloc(1, bytes);
    if (!fresh) {
      std::lock_guard lock(k.m);
      k.live -= bytes;
    }
    return fresh;
  }
  char* c = static_cast<char*>(reused);
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, bytes, size_t(4) << 20),
      [&](const tbb::blocked_range<size_t>& r) { std::memset(c + r.begin(), 0, r.size()); });
  return reused;
}

void free_large_block(void* p, size_t bytes) noexcept {
  if (!p) return;
  if (!kKeepBlocks) return std::free(p);
  KeptBlocks& k = kept_blocks();
  std::lock_guard lock(k.m);
  k.live -= bytes;
  try {
    k.kept.push_back({p, bytes});
    k.kept_bytes += bytes;
  } catch (const std::bad_alloc&) {
    std::free(p);
  }
}

void release_kept_blocks() noexcept {
  KeptBlocks& k = kept_blocks();
  std::vector<KeptBlocks::Block> drop;
  {
    std::lock_guard lock(k.m);
    drop.swap(k.kept);
    k.kept_bytes = 0;
    k.high = k.live;
  }
  for (const KeptBlocks::Block& b : drop) std::free(b.p);
}

size_t kept_block_bytes() {
  KeptBlocks& k = kept_blocks();
  std::lock_guard lock(k.m);
  return k.kept_bytes;
}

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
