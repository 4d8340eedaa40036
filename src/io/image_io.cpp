#include "io/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/check.h"
#include "core/fs.h"
#include "core/oiio.h"
#include "terrain/gdal_util.h"

namespace panomap {
namespace fs = std::filesystem;
namespace {

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), ::tolower);
  return e;
}

std::string temp_name(const std::string& path) {
  // Built by append: GCC 12 warns (-Wrestrict, a false positive) on "." + std::string.
  const fs::path p(path);
  std::string name(1, '.');
  name.append(p.filename().string()).append(".tmp").append(std::to_string(::getpid()));
  name.append(p.extension().string());
  return (p.parent_path() / name).string();
}

// Writes through a temporary file, then renames it into place.
template <typename Fn>
void atomic_write(const std::string& path, Fn&& write) {
  check_output_path(path);
  const std::string tmp = temp_name(path);
  try {
    write(tmp);
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

// Through OpenImageIO's module (core/oiio.h), opened only for the files that need it.
void write_oiio(const std::string& path, int w, int h, int nch, oiio::Pixel type, const void* data,
                double dpi = 0) {
  atomic_write(path, [&](const std::string& tmp) {
    const std::string err = oiio::api().write(path, tmp, w, h, nch, type, data, dpi);
    if (!err.empty()) throw InputError(path + ": could not write the image (" + err + ")");
  });
}

}  // namespace

bool is_vector(const std::string& path) {
  const std::string e = lower_ext(path);
  return e == ".svg" || e == ".pdf";
}

bool is_pdf(const std::string& path) {
  return lower_ext(path) == ".pdf";
}

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  atomic_write(path, write);
}

bool is_tiff(const std::string& path) {
  const std::string ext = lower_ext(path);
  return ext == ".tif" || ext == ".tiff";
}

void check_output_path(const std::string& path) {
  if (path.empty()) throw InputError("output path is empty");
  fs::path p(path);
  std::error_code ec;
  if (fs::is_directory(p, ec))
    throw InputError(path + ": the output path is a folder; expected a file name such as map.png");
  const std::string ext = lower_ext(path);
  if (ext != ".png" && ext != ".tif" && ext != ".tiff" && ext != ".json" && ext != ".csv" &&
      ext != ".exr" && ext != ".svg" && ext != ".pdf" && ext != ".mp4" && ext != ".gpkg")
    throw InputError(path + ": unsupported output format '" + ext +
                     "'; use .png, .tif, .svg or .pdf");
  fs::path dir = p.parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw InputError(path + ": the output folder " + dir.string() + " does not exist");
}

void write_rgba(const std::string& path, const Image<Rgba8>& img, bool with_alpha, double dpi,
                int png_level) {
  const std::string ext = lower_ext(path);
  const bool tiff = ext == ".tif" || ext == ".tiff";
  if (ext != ".png" && !tiff)
    throw InputError(path + ": unsupported output format '" + ext + "'; use .png or .tif");
  const int nch = with_alpha ? 4 : 3;
  if (tiff) {
    std::vector<uint16_t> px(img.size() * size_t(nch));
    for (size_t i = 0; i < img.size(); ++i) {
      const Rgba8 p = img[i];
      const uint8_t v[4] = {p.r, p.g, p.b, p.a};
      for (int c = 0; c < nch; ++c) px[i * size_t(nch) + size_t(c)] = uint16_t(v[c] * 257);
    }
    write_oiio(path, img.width(), img.height(), nch, oiio::Pixel::u16, px.data(), dpi);
    return;
  }
  const std::string png = encode_png(img, {with_alpha, png_level, dpi});
  atomic_write(path, [&](const std::string& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f.write(png.data(), std::streamsize(png.size()));
    f.close();
    if (!f) throw InputError(path + ": could not write the image (disk full or not writable?)");
  });
}

void write_rgb16(const std::string& path, const Image<Rgb16>& img, double dpi) {
  if (!is_tiff(path)) throw InputError(path + ": 16-bit paintings are written as .tif");
  write_oiio(path, img.width(), img.height(), 3, oiio::Pixel::u16, img.data(), dpi);
}

void write_gray8(const std::string& path, const Image<uint8_t>& img) {
  write_oiio(path, img.width(), img.height(), 1, oiio::Pixel::u8, img.data());
}
void write_float(const std::string& path, const Image<float>& img) {
  write_oiio(path, img.width(), img.height(), 1, oiio::Pixel::f32, img.data());
}
// Through GDAL, which tags the second sample as an extra sample (OIIO leaves the TIFF's
// photometric channels and ExtraSamples disagreeing, and every GDAL reader warns).
void write_float2(const std::string& path, const Image<Vec2>& img) {
  atomic_write(path, [&](const std::string& tmp) {
    gdal_init();
    GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
    char** opts = CSLSetNameValue(nullptr, "COMPRESS", "LZW");
    opts = CSLSetNameValue(opts, "PHOTOMETRIC", "MINISBLACK");
    GDALDataset* ds = gtiff->Create(tmp.c_str(), img.width(), img.height(), 2, GDT_Float32, opts);
    CSLDestroy(opts);
    if (!ds) throw InputError(path + ": could not write the image (" + last_gdal_error() + ")");
    CPLErr err = CE_None;
    for (int b = 0; b < 2 && err == CE_None; ++b) {
      GDALRasterBand* band = ds->GetRasterBand(b + 1);
      band->SetDescription(b == 0 ? "gradient.X" : "gradient.Y");
      err = band->RasterIO(GF_Write, 0, 0, img.width(), img.height(),
                           reinterpret_cast<float*>(const_cast<Vec2*>(img.data())) + b, img.width(),
                           img.height(), GDT_Float32, sizeof(Vec2),
                           GSpacing(sizeof(Vec2)) * img.width());
    }
    GDALClose(GDALDataset::ToHandle(ds));
    if (err != CE_None)
      throw InputError(path + ": could not write the image (" + last_gdal_error() + ")");
  });
}
void write_uint32(const std::string& path, const Image<uint32_t>& img) {
  write_oiio(path, img.width(), img.height(), 1, oiio::Pixel::u32, img.data());
}

void write_text(const std::string& path, const std::string& text) {
  atomic_write(path, [&](const std::string& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    f.close();
    if (!f) throw InputError(path + ": could not write the file");
  });
}

void write_channels(const std::string& path, int w, int h, const std::vector<NamedChannel>& ch) {
  std::vector<std::string> names;
  for (const auto& c : ch) names.push_back(c.name);
  const size_t n = ch.size();
  atomic_write(path, [&](const std::string& tmp) {
    const std::string err = oiio::api().write_rows(path, tmp, w, h, names, [&](int y, float* row) {
      for (int x = 0; x < w; ++x) {
        const size_t i = size_t(y) * size_t(w) + size_t(x);
        for (size_t c = 0; c < n; ++c) row[size_t(x) * n + c] = ch[c].value(i);
      }
    });
    if (!err.empty()) throw InputError(path + ": could not write the image (" + err + ")");
  });
}

Image<Rgba8> read_rgba(const std::string& path) {
  if (!is_file(path)) throw InputError(path + ": image not found");
  int w = 0, h = 0, nc = 0;
  std::vector<uint8_t> px;
  if (const std::string err = oiio::api().read8(path, &w, &h, &nc, &px); !err.empty())
    throw InputError(path + ": could not read the image (" + err + ")");
  Image<Rgba8> img(w, h);
  for (size_t i = 0; i < img.size(); ++i) {
    const uint8_t* p = &px[i * size_t(nc)];
    if (nc >= 3)
      img[i] = {p[0], p[1], p[2], nc >= 4 ? p[3] : uint8_t(255)};
    else
      img[i] = {p[0], p[0], p[0], nc == 2 ? p[1] : uint8_t(255)};
  }
  return img;
}

}  // namespace panomap
