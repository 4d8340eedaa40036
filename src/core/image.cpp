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

// Large blocks are whole 2 MB pieces mapped from the system, so that a kept region can be cut:
// munmap frees any page-aligned part of a mapping, so each piece is given back on its own.
constexpr size_t kPiece = size_t(2) << 20;
size_t pieces_of(size_t bytes) {
  return (bytes + kPiece - 1) / kPiece * kPiece;
}

// A fresh mapping of `bytes` (whole pieces) on a 2 MB boundary, zero; nullptr if none.
char* map_fresh(size_t bytes) {
  void* m =
      mmap(nullptr, bytes + kPiece, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (m == MAP_FAILED) return nullptr;
  const uintptr_t base = uintptr_t(m), start = (base + kPiece - 1) / kPiece * kPiece;
  if (start > base) munmap(m, start - base);
  const uintptr_t end = start + bytes, mapped_end = base + bytes + kPiece;
  if (mapped_end > end) munmap(reinterpret_cast<void*>(end), mapped_end - end);
  return reinterpret_cast<char*>(start);
}

// The freed large regions kept for reuse, oldest first (a region of freed neighbours joined
// takes the newer one's place); the bytes handed out (live) and the most ever held, live and
// kept together (the high-water mark). A request takes the front of the smallest kept region
// that holds it, so the channels of one size serve those of another (a Vec2 channel two float
// ones) where a pool of same-size blocks had mapped fresh ones (issue 44).
struct KeptBlocks {
  struct Region {
    char* p;
    size_t bytes;
  };
  std::mutex m;
  std::vector<Region> kept;
  size_t live = 0, kept_bytes = 0, high = 0;
};
KeptBlocks& kept_blocks() {
  static auto* k = new KeptBlocks;  // never destroyed: rasters may outlive static destructors
  return *k;
}

}  // namespace

void* large_block(size_t bytes) {
  if (!kKeepBlocks) return std::calloc(1, bytes);
  const size_t n = pieces_of(bytes);
  KeptBlocks& k = kept_blocks();
  char* reused = nullptr;
  std::vector<KeptBlocks::Region> drop;
  {
    std::lock_guard lock(k.m);
    drop.reserve(k.kept.size());  // the one allocation here, before anything changes
    auto best = k.kept.end();
    for (auto it = k.kept.begin(); it != k.kept.end(); ++it)
      if (it->bytes >= n && (best == k.kept.end() || it->bytes < best->bytes)) best = it;
    if (best != k.kept.end()) {
      reused = best->p;
      best->p += n;
      best->bytes -= n;
      if (best->bytes == 0) k.kept.erase(best);
      k.kept_bytes -= n;
    } else {
      // A fresh region: first free the oldest kept ones that would take the process past its
      // high-water mark (their pages are the system's again, and often this region's).
      size_t d = 0;
      while (d < k.kept.size() && k.live + k.kept_bytes + n > k.high) {
        k.kept_bytes -= k.kept[d].bytes;
        drop.push_back(k.kept[d++]);
      }
      k.kept.erase(k.kept.begin(), k.kept.begin() + long(d));
    }
    k.live += n;
    k.high = std::max(k.high, k.live + k.kept_bytes);
  }
  for (const KeptBlocks::Region& r : drop) munmap(r.p, r.bytes);
  if (!reused) {
    char* fresh = map_fresh(n);
    if (!fresh) {
      std::lock_guard lock(k.m);
      k.live -= n;
    }
    return fresh;
  }
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, bytes, size_t(4) << 20),
      [&](const tbb::blocked_range<size_t>& r) { std::memset(reused + r.begin(), 0, r.size()); });
  return reused;
}

void free_large_block(void* p, size_t bytes) noexcept {
  if (!p) return;
  if (!kKeepBlocks) return std::free(p);
  KeptBlocks::Region r{static_cast<char*>(p), pieces_of(bytes)};
  KeptBlocks& k = kept_blocks();
  std::lock_guard lock(k.m);
  k.live -= r.bytes;
  k.kept_bytes += r.bytes;
  // Joined with kept neighbours in memory (parts of one mapping, or mappings side by side:
  // munmap takes any range of whole pages), so a large request finds them whole again.
  for (size_t i = 0; i < k.kept.size();) {
    const KeptBlocks::Region& q = k.kept[i];
    if (q.p + q.bytes == r.p || r.p + r.bytes == q.p) {
      r = {std::min(q.p, r.p), q.bytes + r.bytes};
      k.kept.erase(k.kept.begin() + long(i));
    } else {
      ++i;
    }
  }
  try {
    k.kept.push_back(r);
  } catch (const std::bad_alloc&) {
    k.kept_bytes -= r.bytes;
    munmap(r.p, r.bytes);
  }
}

void release_kept_blocks() noexcept {
  KeptBlocks& k = kept_blocks();
  std::vector<KeptBlocks::Region> drop;
  {
    std::lock_guard lock(k.m);
    drop.swap(k.kept);
    k.kept_bytes = 0;
    k.high = k.live;
  }
  for (const KeptBlocks::Region& r : drop) munmap(r.p, r.bytes);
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
