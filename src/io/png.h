// 8-bit PNG encoding (issue 44): the rows Up-filtered in parallel, the whole image deflated in
// one pass by libdeflate, the chunks framed by libpng. At poster size libdeflate's level 1
// writes a smaller file (21.1 MB) in 0.27 s where zlib's level 2 took 0.69 s (21.6 MB).
#pragma once
#include <string>

#include "core/color.h"
#include "core/image.h"

namespace panomap {

constexpr int kDefaultPngLevel = 1;  // libdeflate's: 1 fastest .. 12 smallest
struct PngOptions {
  bool alpha = false;  // RGBA, else RGB
  int level = kDefaultPngLevel;
  double dpi = 0;  // > 0: written as the pHYs resolution
};

// The PNG file's bytes.
std::string encode_png(const Image<Rgba8>& img, const PngOptions& o = {});

}  // namespace panomap
