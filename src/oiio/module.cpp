// panomap-oiio.so: every OpenImageIO call of panomap, opened by core/oiio.cpp when a file
// first needs one, so that a run which writes a PNG never loads OpenImageIO's libraries.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/oiio.h"

namespace panomap::oiio {
namespace {

OIIO::TypeDesc type_of(Pixel p) {
  switch (p) {
    case Pixel::u8:
      return OIIO::TypeDesc::UINT8;
    case Pixel::u16:
      return OIIO::TypeDesc::UINT16;
    case Pixel::u32:
      return OIIO::TypeDesc::UINT32;
    case Pixel::f32:
      return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::UNKNOWN;
}

std::string lower_ext(const std::string& name) {
  std::string e = std::filesystem::path(name).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), ::tolower);
  return e;
}

std::string write(const std::string& name, const std::string& file, int width, int height,
                  int channels, Pixel type, const void* data, double dpi) {
  auto out = OIIO::ImageOutput::create(name);  // the format from the real name's extension
  if (!out) return "unsupported output format; use .png or .tif";
  OIIO::ImageSpec spec(width, height, channels, type_of(type));
  if (channels == 4) {
    spec.alpha_channel = 3;
    spec.attribute("oiio:UnassociatedAlpha", 1);  // our layers are straight alpha
  }
  const std::string ext = lower_ext(name);
  if (ext == ".png") {  // the layers' 8-bit grey PNGs; the painting's are io/png.h's
    spec.attribute("png:compressionLevel", 2);
    spec.attribute("png:filter", 0x20);  // Up alone, not libpng's search over all five
  }
  if (ext == ".tif" || ext == ".tiff") spec.attribute("compression", "lzw");
  if (dpi > 0) {  // PNG pHYs (OIIO converts to pixels per metre), TIFF X/YResolution
    spec.attribute("XResolution", float(dpi));
    spec.attribute("YResolution", float(dpi));
    spec.attribute("ResolutionUnit", "inch");
  }
  if (!out->open(file, spec) || !out->write_image(type_of(type), data) || !out->close())
    return out->geterror();
  return {};
}

std::string write_rows(const std::string& name, const std::string& file, int width, int height,
                       const std::vector<std::string>& channel_names,
                       const std::function<void(int, float*)>& row) {
  auto out = OIIO::ImageOutput::create(name);
  if (!out) return "this build of OpenImageIO cannot write " + lower_ext(name);
  const int nch = int(channel_names.size());
  OIIO::ImageSpec spec(width, height, nch, OIIO::TypeDesc::FLOAT);
  spec.channelnames = channel_names;
  spec.attribute("compression", "zip");
  if (!out->open(file, spec)) return out->geterror();
  std::vector<float> buf(size_t(width) * size_t(nch));
  for (int y = 0; y < height; ++y) {
    row(y, buf.data());
    if (!out->write_scanline(y, 0, OIIO::TypeDesc::FLOAT, buf.data())) return out->geterror();
  }
  if (!out->close()) return out->geterror();
  return {};
}

std::string read8(const std::string& path, int* width, int* height, int* channels,
                  std::vector<uint8_t>* pixels) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // keep straight alpha as stored
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) return OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  *width = spec.width, *height = spec.height, *channels = spec.nchannels;
  pixels->resize(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, pixels->data()))
    return in->geterror();
  return {};
}

std::string cover(const std::string& path, int width, int height, int x0, int y0, int w, int h,
                  std::vector<float>* rgb) {
  OIIO::ImageBuf src(path);
  if (!src.read(0, 0, true, OIIO::TypeDesc::FLOAT)) return src.geterror();
  const auto& spec = src.spec();
  // Cover the picture, keeping the image's aspect (crop the excess, centred); only the
  // window's part of the resized image is computed.
  const double sc = std::max(double(width) / spec.width, double(height) / spec.height);
  const int rw = std::max(width, int(std::ceil(spec.width * sc)));
  const int rh = std::max(height, int(std::ceil(spec.height * sc)));
  const int ox = (rw - width) / 2 + x0, oy = (rh - height) / 2 + y0;
  OIIO::ImageSpec part(w, h, spec.nchannels, OIIO::TypeDesc::FLOAT);
  part.x = ox;
  part.y = oy;
  part.full_x = part.full_y = 0;
  part.full_width = rw;
  part.full_height = rh;
  OIIO::ImageBuf resized(part);
  if (!OIIO::ImageBufAlgo::resize(resized, src)) return resized.geterror();
  std::vector<float> px(size_t(std::max(3, spec.nchannels)));
  rgb->resize(size_t(w) * size_t(h) * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      resized.getpixel(x + ox, y + oy, px.data(), spec.nchannels);
      float* o = rgb->data() + (size_t(y) * size_t(w) + size_t(x)) * 3;
      for (int c = 0; c < 3; ++c) o[c] = spec.nchannels >= 3 ? px[size_t(c)] : px[0];
    }
  return {};
}

std::string encode_jpeg(int width, int height, const uint8_t* rgb, int quality,
                        std::vector<unsigned char>* jpeg) {
  OIIO::Filesystem::IOVecOutput proxy(*jpeg);
  auto out = OIIO::ImageOutput::create("jpg");
  if (!out) return "OpenImageIO has no JPEG writer";
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("Compression", "jpeg:" + std::to_string(quality));
  // Full-resolution colour: 4:2:0 blurred the trees' colour into the ground's.
  spec.attribute("jpeg:subsampling", "4:4:4");
  if (!out->set_ioproxy(&proxy) || !out->open("layer.jpg", spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, rgb) || !out->close())
    return out->geterror();
  return {};
}

const Api kApi{kAbi, write, write_rows, read8, cover, encode_jpeg};

}  // namespace
}  // namespace panomap::oiio

extern "C" __attribute__((visibility("default"))) const panomap::oiio::Api* panomap_oiio_api() {
  return &panomap::oiio::kApi;
}
