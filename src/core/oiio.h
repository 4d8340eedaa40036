// OpenImageIO, loaded when a file first needs it (issue 44). Linked into the program, its
// libraries (Debian's build pulls in 260, OpenVDB, OpenCV and DICOM among them) cost every run
// 0.24 s of symbol binding before main, a fifth of a preview, though a PNG painting never calls
// it: PNGs are written by io/png.h and brushes read by GDAL. TIFF, EXR and JPEG output, the sky
// image and read_rgba go through the module panomap-oiio.so, which holds every OpenImageIO call.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace panomap::oiio {

enum class Pixel : int { u8, u16, u32, f32 };

// The module's functions. Each returns "" on success, else OpenImageIO's error text, which the
// caller words as InputError or InternalError with the file's name.
struct Api {
  int abi;  // kAbi of the header the module was built with
  // Writes `data` (width x height x channels, interleaved, of `type`) to `file` in the format
  // of `name`'s extension (the real name; `file` is its temporary), LZW for TIFF, zip for EXR,
  // dpi > 0 as the file's resolution, a fourth channel as straight alpha.
  std::string (*write)(const std::string& name, const std::string& file, int width, int height,
                       int channels, Pixel type, const void* data, double dpi);
  // A float image with named channels, a row at a time: row(y, out) fills width x channels.
  std::string (*write_rows)(const std::string& name, const std::string& file, int width, int height,
                            const std::vector<std::string>& channel_names,
                            const std::function<void(int, float*)>& row);
  // Reads any image as 8-bit, straight alpha as stored.
  std::string (*read8)(const std::string& path, int* width, int* height, int* channels,
                       std::vector<uint8_t>* pixels);
  // The image resized to cover width x height (its aspect kept, the excess cropped, centred),
  // only the window (x0, y0, w, h) computed: RGB float, w x h x 3.
  std::string (*cover)(const std::string& path, int width, int height, int x0, int y0, int w, int h,
                       std::vector<float>* rgb);
  // RGB 8-bit as a 4:4:4 JPEG in memory.
  std::string (*encode_jpeg)(int width, int height, const uint8_t* rgb, int quality,
                             std::vector<unsigned char>* jpeg);
};
inline constexpr int kAbi = 1;

// The module, opened on first use (thread-safe); throws InternalError naming where it looked
// if it cannot be opened. Looked for beside the program (a build folder), then in the install
// prefix's lib/panomap, or at $PANOMAP_OIIO_MODULE.
const Api& api();

}  // namespace panomap::oiio
