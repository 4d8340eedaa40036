#include "strokes/brush.h"

#include <OpenImageIO/imagebuf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/check.h"
#include "core/fs.h"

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

Brush load_brush(const std::string& path) {
  if (!is_file(path)) throw InputError(path + ": brush image not found");
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // tone must not be premultiplied by alpha
  OIIO::ImageBuf buf(path, 0, 0, nullptr, &config);
  if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT))
    throw InputError(path + ": could not read the brush image (" + buf.geterror() + ")");
  const auto& spec = buf.spec();
  if (spec.width < 1 || spec.height < 1 || spec.width > 4096 || spec.height > 4096)
    throw InputError(path + ": brush image must be between 1x1 and 4096x4096 pixels");
  Brush b;
  b.path = path;
  b.alpha = Image<float>(spec.width, spec.height);
  b.tone = Image<float>(spec.width, spec.height, 1.0f);
  const int nc = spec.nchannels;
  const int ai = spec.alpha_channel >= 0 ? spec.alpha_channel : (nc == 2 || nc == 4 ? nc - 1 : -1);
  std::vector<float> px(static_cast<size_t>(nc), 0.0f);
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) {
      buf.getpixel(x, y, px.data(), nc);
      float lum = nc >= 3 ? 0.2126f * px[0] + 0.7152f * px[1] + 0.0722f * px[2] : px[0];
      if (ai >= 0) {
        b.alpha(x, y) = std::clamp(px[size_t(ai)], 0.0f, 1.0f);
        b.tone(x, y) = std::clamp(lum, 0.0f, 1.5f);
      } else {
        b.alpha(x, y) = std::clamp(lum, 0.0f, 1.0f);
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
