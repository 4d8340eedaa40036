// Image files: PNG through io/png.h, TIFF and EXR through OpenImageIO (core/oiio.h). Every
// file is written to a temporary name in the target folder and renamed, so a failed run never
// leaves a half-written file.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/image.h"
#include "core/vec.h"
#include "io/png.h"

namespace panomap {

// Checks that `path` can be written (its folder exists, it is not a folder) before the
// expensive work starts. Throws InputError naming the path.
void check_output_path(const std::string& path);

// Whether `path` names a TIFF (.tif or .tiff, any case).
bool is_tiff(const std::string& path);
// Whether the path names a vector painting (.svg, .pdf).
bool is_vector(const std::string& path);
bool is_pdf(const std::string& path);
// Writes a file through `write(temporary name)`, then renames it into place; on failure the
// temporary is removed and nothing is left behind.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write);

// PNG (8-bit, io/png.h, deflated at `png_level`) or TIFF (16-bit container) by extension; RGB
// or RGBA; dpi > 0 is written as the file's resolution (PNG pHYs, TIFF X/YResolution in inches).
void write_rgba(const std::string& path, const Image<Rgba8>& img, bool with_alpha, double dpi = 0,
                int png_level = kDefaultPngLevel);
// A 16-bit RGB TIFF (the painting from composite16).
void write_rgb16(const std::string& path, const Image<Rgb16>& img, double dpi = 0);
void write_gray8(const std::string& path, const Image<uint8_t>& img);
void write_float(const std::string& path, const Image<float>& img);      // 32-bit TIFF
void write_float2(const std::string& path, const Image<Vec2>& img);      // 2-channel TIFF
void write_uint32(const std::string& path, const Image<uint32_t>& img);  // 32-bit TIFF
void write_text(const std::string& path, const std::string& text);

Image<Rgba8> read_rgba(const std::string& path);

// One multichannel float image with named channels, written a row at a time (no 19 Mpx x
// channels buffer): for an EXR G-buffer dump that opens in any compositor.
struct NamedChannel {
  std::string name;
  std::function<float(size_t)> value;  // pixel index -> value
};
void write_channels(const std::string& path, int width, int height,
                    const std::vector<NamedChannel>& channels);

}  // namespace panomap
