#include "strokes/brush.h"

#include <gdal_priv.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/check.h"
#include "core/fs.h"
#include "terrain/gdal_util.h"

namespace panomap {

float Brush::sample(const Image<float>& im, float u, float v) {
  if (im.empty()) return 0;
  float x = std::clamp(u, 0.0f, 1.0f) * float(im.width()) - 0.5f;
  float y = std::clamp(v, 0.0f, 1.0f) * float(im.height()) - 0.5f;
  int x0 = std::clamp(int(std::floor(x)), 0, im.width() - 1);
  int y0 = std::clamp(int(std::floor(y)), 0, im.height() - 1);
  int x1 = std::min(x0 + 1, im.width() - 1), y1 = std::min(y0 + 1, im.height() - 1);
  float ax = std::clamp(x - float(x0), 0.0f, 1.0f), ay = std::clamp(y - float(y0), 0.0f, 1.0f);
  return (im(x0, y0) * (1 - ax) + im(x1, y0) * ax) * (1 - ay) +
         (im(x0, y1) * (1 - ax) + im(x1, y1) * ax) * ay;
}

float Brush::tone_across(float u) const {
  if (tone.empty() || alpha.empty()) return 1;
  const int x = std::clamp(int(u * float(alpha.width())), 0, alpha.width() - 1);
  float a = 0, t = 0;
  for (int y = 0; y < alpha.height(); ++y) a += alpha(x, y), t += alpha(x, y) * tone(x, y);
  return a > 0 ? t / a : 1;
}

float core_tone_of(const Brush& b) {
  if (b.tone.empty() || b.alpha.empty()) return 1;
  float peak = 0, lo = 1e9f, hi = -1e9f;
  for (size_t i = 0; i < b.alpha.size(); ++i) peak = std::max(peak, b.alpha[i]);
  for (size_t i = 0; i < b.alpha.size(); ++i)
    if (b.alpha[i] >= 0.5f * peak) lo = std::min(lo, b.tone[i]), hi = std::max(hi, b.tone[i]);
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < b.alpha.size(); ++i)
    if (b.alpha[i] >= 0.5f * peak && b.tone[i] >= (lo + hi) / 2) sum += b.tone[i], ++n;
  return n && peak > 0 ? float(sum / n) : 1;
}

// Through GDAL, which every run has loaded for the DEM: OpenImageIO's libraries would cost
// 0.24 s to load (core/oiio.h). Values as stored, 8- and 16-bit scaled to 0-1, straight alpha
// (a PNG's is), a palette expanded.
Brush load_brush(const std::string& path) {
  if (!is_file(path)) throw InputError(path + ": brush image not found");
  gdal_init();
  DatasetPtr ds(GDALDataset::FromHandle(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!ds) throw InputError(path + ": could not read the brush image (" + last_gdal_error() + ")");
  const int width = ds->GetRasterXSize(), height = ds->GetRasterYSize();
  if (width < 1 || height < 1 || width > 4096 || height > 4096)
    throw InputError(path + ": brush image must be between 1x1 and 4096x4096 pixels");
  const size_t n = size_t(width) * size_t(height);
  std::vector<std::vector<float>> bands;
  int ai = -1;
  for (int b = 1; b <= ds->GetRasterCount(); ++b) {
    GDALRasterBand* band = ds->GetRasterBand(b);
    std::vector<float> v(n);
    if (band->RasterIO(GF_Read, 0, 0, width, height, v.data(), width, height, GDT_Float32, 0, 0) !=
        CE_None)
      throw InputError(path + ": could not read the brush image (" + last_gdal_error() + ")");
    const GDALDataType t = band->GetRasterDataType();
    if (const GDALColorTable* ct = band->GetColorTable(); ct && ds->GetRasterCount() == 1) {
      bands.assign(4, std::vector<float>(n));
      for (size_t i = 0; i < n; ++i) {
        const GDALColorEntry* e = ct->GetColorEntry(int(v[i]));
        const short c[4] = {e ? e->c1 : short(0), e ? e->c2 : short(0), e ? e->c3 : short(0),
                            e ? e->c4 : short(0)};
        for (int k = 0; k < 4; ++k) bands[size_t(k)][i] = float(c[k]) * (1 / 255.0f);
      }
      ai = 3;
      break;
    }
    const float scale = t == GDT_Byte ? 1 / 255.0f : t == GDT_UInt16 ? 1 / 65535.0f : 1.0f;
    if (scale != 1.0f)
      for (float& x : v) x *= scale;
    if (band->GetColorInterpretation() == GCI_AlphaBand) ai = b - 1;
    bands.push_back(std::move(v));
  }
  const int nc = int(bands.size());
  if (ai < 0 && (nc == 2 || nc == 4)) ai = nc - 1;
  Brush b;
  b.path = path;
  b.alpha = Image<float>(width, height);
  b.tone = Image<float>(width, height, 1.0f);
  for (size_t i = 0; i < n; ++i) {
    const float lum = nc >= 3
                          ? 0.2126f * bands[0][i] + 0.7152f * bands[1][i] + 0.0722f * bands[2][i]
                          : bands[0][i];
    if (ai >= 0) {
      b.alpha[i] = std::clamp(bands[size_t(ai)][i], 0.0f, 1.0f);
      b.tone[i] = std::clamp(lum, 0.0f, 1.5f);
    } else {
      b.alpha[i] = std::clamp(lum, 0.0f, 1.0f);
    }
  }
  b.core_tone = core_tone_of(b);
  return b;
}

std::vector<Brush> load_brushes(const std::vector<std::string>& paths, const std::string& key) {
  if (paths.empty()) throw InputError(key + ": expected at least one brush image");
  std::vector<Brush> out;
  for (const auto& p : paths) out.push_back(load_brush(p));
  return out;
}

}  // namespace panomap
