// Image<T>: the one raster type every stage uses. Row-major, contiguous, value semantics.
#pragma once
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <span>
#include <type_traits>
#include <vector>

#include "core/check.h"

namespace panomap {

// A pixel rectangle of the picture: [x0, x0 + width) x [y0, y0 + height) (a tile, issue 18).
struct PixelWindow {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  int x1() const { return x0 + width; }
  int y1() const { return y0 + height; }
  bool operator==(const PixelWindow&) const = default;
};

// Blocks of kLargeBlock or more (a poster's channels and layers) come from large_block():
// fresh zero pages from the system, or cut from a region earlier rasters freed, zeroed again
// (whole 2 MB pieces, so a freed Vec2 channel serves two float ones). A poster allocates and frees
// 19 Mpx channels in turn, about 3.5 GB against a peak of 1.4 GB; on a virtual machine that reports
// free pages to its host (as this one does) pages handed back cost ~2 s/GB to touch again, a kept
// block 0.03 s/GB to zero (issue 44). Kept blocks never take the process past its own high-water
// mark: a fresh block beyond it frees them first.
inline constexpr size_t kLargeBlock = size_t(8) << 20;
void* large_block(size_t bytes);
void free_large_block(void* p, size_t bytes) noexcept;
// Frees the kept blocks (panomap serve, after a final render: a server keeps no poster's
// worth of memory between requests).
void release_kept_blocks() noexcept;
size_t kept_block_bytes();  // what is kept now

// Pixel storage from calloc (or large_block), with plain pixel values left as the zero bytes
// it returns. A poster-sized channel comes as fresh pages from the system, which are zero
// already; zeroing them again in user space would take one page fault per 4 KB, serially,
// which costs more than the writes themselves.
template <typename T>
struct PixelAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = PixelAllocator<U>;
  };
  using value_type = T;
  PixelAllocator() = default;
  template <typename U>
  PixelAllocator(const PixelAllocator<U>&) noexcept {}
  T* allocate(size_t n) {
    if (n > std::numeric_limits<size_t>::max() / sizeof(T)) throw std::bad_alloc();
    void* p = n * sizeof(T) >= kLargeBlock ? large_block(n * sizeof(T)) : std::calloc(n, sizeof(T));
    if (!p && n) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) noexcept {
    if (n * sizeof(T) >= kLargeBlock)
      free_large_block(p, n * sizeof(T));
    else
      std::free(p);
  }
  template <typename U>
  bool operator==(const PixelAllocator<U>&) const noexcept {
    return true;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    // Plain pixel values (trivially copyable aggregates: implicit-lifetime types) start their
    // life in the zeroed storage, without a write.
    if constexpr (sizeof...(Args) == 0 && std::is_trivially_copyable_v<U>)
      (void)p;
    else
      ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

// Maps the pages of a fresh block writable in a few system calls spread over the threads,
// instead of one fault per page later. Stages mostly read a pixel before they write it
// (compositing over, occupancy tests), and a read of an untouched page would map the shared
// zero page only for the write after it to fault again. Both leave a block under
// kLargeBlock alone: there the system calls cost more than the faults.
void prefault(void* data, size_t bytes);
// Advises huge pages for a large block (before its first touch), where the system allows them.
void huge_pages(void* data, size_t bytes);

// A large array of plain values, such as a surface's per-vertex data: zero from calloc, its
// pages mapped huge and over the threads before the first write (prefault), which on this
// kind of machine saves about 0.1 s per 40 MB against one fault per 4 KB.
template <typename T>
using PixelVector = std::vector<T, PixelAllocator<T>>;
template <typename T>
PixelVector<T> pixel_vector(size_t n) {
  static_assert(std::is_trivially_copyable_v<T>);
  PixelVector<T> v(n);
  prefault(v.data(), n * sizeof(T));
  return v;
}

template <typename T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, T fill = T{}) : width_(width), height_(height) {
    PANOMAP_CHECK(width >= 0 && height >= 0);
    const size_t n = size_t(width) * size_t(height);
    if constexpr (std::is_trivially_copyable_v<T>) {
      data_.resize(n);  // zero bytes, see PixelAllocator
      constexpr size_t kChunk = (size_t(1) << 20) / sizeof(T) + 1;
      T* d = data_.data();
      if (is_zero(fill)) {
        prefault(d, n * sizeof(T));
      } else if (n <= kChunk) {
        std::fill(d, d + n, fill);
      } else {
        huge_pages(d, n * sizeof(T));
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kChunk),
                          [&](const tbb::blocked_range<size_t>& r) {
                            std::fill(d + r.begin(), d + r.end(), fill);
                          });
      }
    } else {
      data_.assign(n, fill);
    }
  }

  int width() const { return width_; }
  int height() const { return height_; }
  size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  size_t index(int x, int y) const { return size_t(y) * size_t(width_) + size_t(x); }

  T& operator()(int x, int y) { return data_[index(x, y)]; }
  const T& operator()(int x, int y) const { return data_[index(x, y)]; }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }

  std::span<T> pixels() { return data_; }
  std::span<const T> pixels() const { return data_; }
  std::span<T> row(int y) { return std::span<T>(data_).subspan(index(0, y), size_t(width_)); }
  std::span<const T> row(int y) const {
    return std::span<const T>(data_).subspan(index(0, y), size_t(width_));
  }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }

  bool operator==(const Image&) const = default;

 private:
  static bool is_zero(const T& v) {
    const auto* b = reinterpret_cast<const unsigned char*>(&v);
    return std::all_of(b, b + sizeof(T), [](unsigned char c) { return c == 0; });
  }
  int width_ = 0;
  int height_ = 0;
  std::vector<T, PixelAllocator<T>> data_;
};

}  // namespace panomap
