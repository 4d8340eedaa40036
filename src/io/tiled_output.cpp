#include "io/tiled_output.h"

#include <cpl_string.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "core/check.h"
#include "io/image_io.h"

namespace panomap {
namespace fs = std::filesystem;

TiledOutput::TiledOutput(const std::string& path, int width, int height, double dpi)
    : path_(path), dpi_(dpi) {
  gdal_init();
  check_output_path(path);
  const fs::path p(path);
  // Built by append: GCC 12 warns (-Wrestrict, a false positive) on "." + std::string.
  std::string name(1, '.');
  name.append(p.filename().string()).append(".tiles").append(std::to_string(::getpid()));
  scratch_ = (p.parent_path() / name.append(".tif")).string();
  // GDAL's block cache is memory too: each tile is flushed to disk after it is written.
  GDALSetCacheMax64(std::min<GIntBig>(GDALGetCacheMax64(), GIntBig(256) << 20));
  GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!gtiff) throw InternalError("GDAL has no GTiff driver");
  // Tiled and uncompressed: tiles land in any order, and the copy at the end reads it fast.
  CPLStringList opts;
  opts.SetNameValue("TILED", "YES");
  opts.SetNameValue("BLOCKXSIZE", "256");
  opts.SetNameValue("BLOCKYSIZE", "256");
  opts.SetNameValue("BIGTIFF", "YES");
  opts.SetNameValue("INTERLEAVE", "PIXEL");
  ds_.reset(gtiff->Create(scratch_.c_str(), width, height, 3, GDT_Byte, opts.List()));
  if (!ds_)
    throw InputError(fmt::format("-o {}: cannot write {} ({})", path, scratch_, last_gdal_error()));
}

TiledOutput::~TiledOutput() {
  ds_.reset();
  std::error_code ec;
  fs::remove(scratch_, ec);
}

void write_rgb(GDALDataset* ds, const Image<Rgba8>& img, int x0, int y0, const std::string& path) {
  std::vector<uint8_t> rgb(img.size() * 3);
  for (size_t i = 0; i < img.size(); ++i) {
    rgb[3 * i] = img[i].r;
    rgb[3 * i + 1] = img[i].g;
    rgb[3 * i + 2] = img[i].b;
  }
  int bands[3] = {1, 2, 3};
  if (ds->RasterIO(GF_Write, x0, y0, img.width(), img.height(), rgb.data(), img.width(),
                   img.height(), GDT_Byte, 3, bands, 3, 3 * img.width(), 1, nullptr) != CE_None)
    throw InternalError("writing " + path + ": " + last_gdal_error());
}

void TiledOutput::write(const Image<Rgba8>& img, int x0, int y0) {
  write_rgb(ds_.get(), img, x0, y0, path_);
  ds_->FlushCache();
}

void TiledOutput::finish() {
  ds_->FlushCache();
  write_poster(ds_.get(), path_, dpi_);
}

void write_poster(GDALDataset* src, const std::string& path, double dpi) {
  const bool tiff = is_tiff(path);
  if (dpi > 0) {  // the painting's resolution, in pixels per inch
    src->SetMetadataItem("TIFFTAG_XRESOLUTION", fmt::format("{:g}", dpi).c_str());
    src->SetMetadataItem("TIFFTAG_YRESOLUTION", fmt::format("{:g}", dpi).c_str());
    src->SetMetadataItem("TIFFTAG_RESOLUTIONUNIT", "2");
  }
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(tiff ? "COG" : "PNG");
  if (!drv) throw InternalError(std::string("GDAL has no ") + (tiff ? "COG" : "PNG") + " driver");
  CPLStringList opts;
  if (tiff) {
    opts.SetNameValue("COMPRESS", "DEFLATE");
    opts.SetNameValue("BIGTIFF", "IF_SAFER");
    opts.SetNameValue("OVERVIEWS", "AUTO");
    opts.SetNameValue("NUM_THREADS", "ALL_CPUS");
  }
  write_atomically(path, [&](const std::string& tmp) {
    DatasetPtr out(drv->CreateCopy(tmp.c_str(), src, FALSE, opts.List(), nullptr, nullptr));
    if (!out) throw InternalError("writing " + path + ": " + last_gdal_error());
    out.reset();
    std::error_code ec;
    fs::remove(tmp + ".aux.xml", ec);  // GDAL's sidecar: the picture needs none
  });
}

}  // namespace panomap
