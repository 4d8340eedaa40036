#include "io/png.h"

#include <libdeflate.h>
#include <png.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <memory>
#include <vector>

#include "core/check.h"

namespace panomap {
namespace {

// The filtered scanlines: each row's filter byte (2, Up: the difference from the row above,
// which on a painting's smooth rows deflates best for its cost) and its bytes.
// Fresh buffers come from calloc with huge pages advised before their first write: a poster's
// 57 MB would otherwise take 14 000 page faults, a third of the deflate's own time here.
using Bytes = std::vector<uint8_t, PixelAllocator<uint8_t>>;
Bytes fresh(size_t n) {
  Bytes b(n);
  huge_pages(b.data(), n);
  return b;
}

Bytes up_filtered(const Image<Rgba8>& img, int channels) {
  const size_t W = size_t(img.width()), stride = 1 + W * size_t(channels);
  Bytes out = fresh(stride * size_t(img.height()));
  tbb::parallel_for(0, img.height(), [&](int y) {
    uint8_t* row = out.data() + stride * size_t(y);
    row[0] = 2;
    const Rgba8* cur = &img(0, y);
    const Rgba8* up = y > 0 ? &img(0, y - 1) : nullptr;
    for (size_t x = 0; x < W; ++x) {
      const uint8_t c[4] = {cur[x].r, cur[x].g, cur[x].b, cur[x].a};
      const uint8_t u[4] = {up ? up[x].r : uint8_t(0), up ? up[x].g : uint8_t(0),
                            up ? up[x].b : uint8_t(0), up ? up[x].a : uint8_t(0)};
      for (int k = 0; k < channels; ++k)
        row[1 + x * size_t(channels) + size_t(k)] = uint8_t(c[k] - u[k]);
    }
  });
  return out;
}

// The zlib stream of the filtered rows, in one libdeflate call.
Bytes deflated(const Bytes& raw, int level) {
  std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> c(
      libdeflate_alloc_compressor(level), libdeflate_free_compressor);
  PANOMAP_CHECK(c != nullptr);
  Bytes out = fresh(libdeflate_zlib_compress_bound(c.get(), raw.size()));
  const size_t n =
      libdeflate_zlib_compress(c.get(), raw.data(), raw.size(), out.data(), out.size());
  PANOMAP_CHECK(n > 0);
  out.resize(n);
  return out;
}

void append(png_structp png, png_bytep data, size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}
void no_flush(png_structp) {}
[[noreturn]] void on_error(png_structp png, png_const_charp) {
  std::longjmp(png_jmpbuf(png), 1);
}
void on_warning(png_structp, png_const_charp) {}

// Signature, IHDR, pHYs, the IDAT chunks and IEND through libpng's chunk writer. Returns false
// on a libpng error (nothing here owns memory that the jump would skip).
bool framed(png_structp png, png_infop info, const Image<Rgba8>& img, const PngOptions& o,
            const Bytes& z, std::string& out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, &out, append, no_flush);
  png_set_IHDR(png, info, png_uint_32(img.width()), png_uint_32(img.height()), 8,
               o.alpha ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (o.dpi > 0) {
    const auto ppm = png_uint_32(std::lround(o.dpi / 0.0254));
    png_set_pHYs(png, info, ppm, ppm, PNG_RESOLUTION_METER);
  }
  png_write_info(png, info);
  constexpr size_t kChunk = size_t(1) << 20;
  for (size_t at = 0; at < z.size(); at += kChunk)
    png_write_chunk(png, reinterpret_cast<png_const_bytep>("IDAT"), z.data() + at,
                    std::min(kChunk, z.size() - at));
  png_write_chunk(png, reinterpret_cast<png_const_bytep>("IEND"), nullptr, 0);
  return true;
}

}  // namespace

std::string encode_png(const Image<Rgba8>& img, const PngOptions& o) {
  PANOMAP_CHECK(o.level >= 1 && o.level <= 12);
  const Bytes z = deflated(up_filtered(img, o.alpha ? 4 : 3), o.level);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, on_error, on_warning);
  PANOMAP_CHECK(png != nullptr);
  png_infop info = png_create_info_struct(png);
  std::string out;
  out.reserve(z.size() + 1024);
  const bool ok = info && framed(png, info, img, o, z, out);
  png_destroy_write_struct(&png, info ? &info : nullptr);
  if (!ok) throw InternalError("could not frame the PNG (libpng)");
  return out;
}

}  // namespace panomap
