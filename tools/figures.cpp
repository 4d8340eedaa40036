// The finish and brushwork figures of issues "A finished panorama" and "Brushwork that reads",
// measured from a render's --layers folder (depth.tif, class.tif, base.png, final.png):
//
//   frame_fill        share of the border pixels that show terrain: the bottom row, and the left
//                     and right columns below the horizon (the median first terrain row), since
//                     only sky may lie above the terrain; where the skyline slopes down at a
//                     side, below that side's own first terrain row, up to a tenth of the height
//   horizon_delta_e   mean CIELAB dE76 between each column's top terrain pixel and the sky 3 px
//                     above it
//   far_near_contrast local L* contrast (std in 9x9 windows of terrain pixels), farthest 15 % of
//                     terrain by depth over the nearest 30 %
//   terrain_share     share of the picture's pixels that show terrain
//   snow_shade_b      mean CIELAB b* of snow pixels in shade in final.png (bluish: below 0)
//   grass_hard_edges  share of grass pixels in base.png with a grass 4-neighbour of the same
//                     light/shade set more than dE76 3 away: the steps of posterised tones
//                     (shrub_hard_edges: the same for the desert's shrub, also strokeless);
//                     pixels within 2 px of water are left out: the shore line drawn there is
//                     a line, not a tone step
//   texture.CLASS     high-pass L* std (pixel minus its 7x7 mean) over the class's pixels in
//                     final.png, divided by the same in base.png laid over sky.png, as the
//                     final is painted (read alone, base.png's transparent sky is black, and
//                     along the skyline the 7x7 mean took that black in)
//   texture_interior.CLASS  the same over the class's interior pixels only, those 3 px or more
//                     from another class (issue 45: at 1600x1000 a class's edges are a large
//                     part of a small patch, and a boundary is not texture)
//   colour.CLASS      [hue in degrees, chroma]: of the CIELAB mean (mean a*, mean b*) over the
//                     class's pixels in final.png (issue 45's palettes from imagery; --stats
//                     gives the image's own per class)
//
// Usage: panomap_figures LAYERS_DIR   (prints one JSON object)
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "terrain/classes.h"

using panomap::Class;
using panomap::kClassCount;
using panomap::kClassNames;

namespace {

struct Plane {
  int w = 0, h = 0, c = 0;
  std::vector<float> v;
  float at(int x, int y, int ch = 0) const { return v[(size_t(y) * w + x) * c + ch]; }
};

Plane read(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::fprintf(stderr, "panomap_figures: cannot read %s\n", path.c_str());
    std::exit(2);
  }
  const OIIO::ImageSpec& s = in->spec();
  Plane p{s.width, s.height, s.nchannels, {}};
  p.v.resize(size_t(p.w) * p.h * p.c);
  in->read_image(0, 0, 0, p.c, OIIO::TypeDesc::FLOAT, p.v.data());
  return p;
}

double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// sRGB (0..1) to CIELAB, D65.
std::array<double, 3> lab(double r, double g, double b) {
  r = srgb_to_linear(r), g = srgb_to_linear(g), b = srgb_to_linear(b);
  const double X = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
  const double Y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double Z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  auto f = [](double t) {
    return t > 216.0 / 24389 ? std::cbrt(t) : (24389.0 / 27 * t + 16) / 116;
  };
  return {116 * f(Y) - 16, 500 * (f(X) - f(Y)), 200 * (f(Y) - f(Z))};
}

std::vector<double> lightness(const Plane& p) {
  std::vector<double> L(size_t(p.w) * p.h);
  for (int y = 0; y < p.h; ++y)
    for (int x = 0; x < p.w; ++x)
      L[size_t(y) * p.w + x] = lab(p.at(x, y, 0), p.at(x, y, 1), p.at(x, y, 2))[0];
  return L;
}

// std of (L - its k x k mean) over the pixels where `mask` holds.
double highpass_std(const std::vector<double>& L, int w, int h, const std::vector<uint8_t>& mask,
                    int k) {
  const int r = k / 2;
  double s = 0, s2 = 0;
  int64_t n = 0;
  for (int y = r; y < h - r; ++y)
    for (int x = r; x < w - r; ++x) {
      if (!mask[size_t(y) * w + x]) continue;
      double m = 0;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) m += L[size_t(y + dy) * w + x + dx];
      const double d = L[size_t(y) * w + x] - m / (k * k);
      s += d, s2 += d * d, ++n;
    }
  if (n < 2) return 0;
  return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
}

// `top` (RGBA, straight alpha) over `under` (RGB or RGBA), as the compositor lays the base on
// the sky; sizes must match.
Plane over(const Plane& top, const Plane& under) {
  if (top.w != under.w || top.h != under.h || top.c < 4 || under.c < 3) {
    std::fprintf(stderr, "panomap_figures: base.png (RGBA) and sky.png differ in size\n");
    std::exit(2);
  }
  Plane out{top.w, top.h, 3, std::vector<float>(size_t(top.w) * top.h * 3)};
  for (int y = 0; y < top.h; ++y)
    for (int x = 0; x < top.w; ++x) {
      const float a = top.at(x, y, 3);
      for (int ch = 0; ch < 3; ++ch)
        out.v[(size_t(y) * top.w + x) * 3 + ch] =
            top.at(x, y, ch) * a + under.at(x, y, ch) * (1 - a);
    }
  return out;
}

// The --layers files the figures read, and which pixels are terrain.
struct Layers {
  Plane depth, cls, fin, base, shade, base_on_sky;
  int w = 0, h = 0;
  bool terrain(int x, int y) const { return depth.at(x, y) > 0; }
  int code(int x, int y) const { return int(std::lround(cls.at(x, y) * 255)); }
};

// The first terrain row of each column (-1: none).
std::vector<int> terrain_tops(const Layers& l) {
  std::vector<int> top(size_t(l.w), -1);
  for (int x = 0; x < l.w; ++x)
    for (int y = 0; y < l.h; ++y)
      if (l.terrain(x, y)) {
        top[size_t(x)] = y;
        break;
      }
  return top;
}

// Frame fill: the share of the bottom row and of the side columns below the horizon that is
// terrain.
double frame_fill(const Layers& l, const std::vector<int>& top) {
  std::vector<int> tops;
  for (int t : top)
    if (t >= 0) tops.push_back(t);
  std::sort(tops.begin(), tops.end());
  const int w = l.w, h = l.h, horizon = tops.empty() ? h : tops[tops.size() / 2];
  int64_t border = 0, filled = 0;
  for (int x = 0; x < w; ++x) border += 1, filled += l.terrain(x, h - 1);
  for (int x : {0, w - 1}) {
    const int from =
        std::min(std::max(horizon, top[size_t(x)] < 0 ? h : top[size_t(x)]), horizon + h / 10);
    for (int y = from; y < h - 1; ++y) border += 1, filled += l.terrain(x, y);
  }
  return border ? double(filled) / double(border) : 0;
}

// The mean CIELAB difference across the skyline, 3 px apart.
double horizon_delta_e(const Layers& l, const std::vector<int>& top) {
  double de = 0;
  int nde = 0;
  for (int x = 0; x < l.w; ++x) {
    const int t = top[size_t(x)];
    if (t < 3) continue;
    const auto a = lab(l.fin.at(x, t, 0), l.fin.at(x, t, 1), l.fin.at(x, t, 2));
    const auto b = lab(l.fin.at(x, t - 3, 0), l.fin.at(x, t - 3, 1), l.fin.at(x, t - 3, 2));
    de += std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    ++nde;
  }
  return nde ? de / nde : 0.0;
}

// The local lightness contrast (9 x 9 standard deviation) of the far 15 % of the terrain's
// depths against the near 30 %; `terrain` gets the terrain's share of the picture.
double far_near_contrast(const Layers& l, const std::vector<double>& L, double& terrain) {
  const int w = l.w, h = l.h;
  std::vector<float> ds;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (l.terrain(x, y)) ds.push_back(l.depth.at(x, y));
  terrain = double(ds.size()) / (double(w) * h);
  std::sort(ds.begin(), ds.end());
  const float near_cut = ds.empty() ? 0 : ds[size_t(0.30 * (ds.size() - 1))];
  const float far_cut = ds.empty() ? 0 : ds[size_t(0.85 * (ds.size() - 1))];
  double cn = 0, cf = 0;
  int64_t nn = 0, nf = 0;
  for (int y = 4; y < h - 4; ++y)
    for (int x = 4; x < w - 4; ++x) {
      if (!l.terrain(x, y)) continue;
      const float d = l.depth.at(x, y);
      if (d > near_cut && d < far_cut) continue;
      double s = 0, s2 = 0;
      int n = 0;
      for (int dy = -4; dy <= 4; ++dy)
        for (int dx = -4; dx <= 4; ++dx)
          if (l.terrain(x + dx, y + dy)) {
            const double v = L[size_t(y + dy) * w + x + dx];
            s += v, s2 += v * v, ++n;
          }
      const double sd = std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
      if (d <= near_cut)
        cn += sd, ++nn;
      else
        cf += sd, ++nf;
    }
  return nn && nf && cn > 0 ? (cf / nf) / (cn / nn) : 0;
}

// Texture per class: the painting's high-passed lightness against the base's.
void print_textures(const Layers& l, const std::vector<double>& L, const std::vector<double>& Lb) {
  for (int k = 1; k < kClassCount; ++k) {
    std::vector<uint8_t> mask(size_t(l.w) * l.h, 0);
    int64_t n = 0;
    for (int y = 0; y < l.h; ++y)
      for (int x = 0; x < l.w; ++x)
        if (l.terrain(x, y) && l.code(x, y) == k) mask[size_t(y) * l.w + x] = 1, ++n;
    if (n < 1000) continue;
    const double tb = highpass_std(Lb, l.w, l.h, mask, 7), tf = highpass_std(L, l.w, l.h, mask, 7);
    std::printf(", \"texture_%s\": %.3f", kClassNames[size_t(k)].data(), tb > 0 ? tf / tb : 0.0);
  }
}

// Whether every pixel within 3 px of (x, y) is terrain of class k.
bool interior(const Layers& l, int x, int y, int k) {
  for (int dy = -3; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= l.w || yy >= l.h) return false;
      if (!l.terrain(xx, yy) || l.code(xx, yy) != k) return false;
    }
  return true;
}

void print_interior_textures(const Layers& l, const std::vector<double>& L,
                             const std::vector<double>& Lb) {
  for (int k = 1; k < kClassCount; ++k) {
    std::vector<uint8_t> mask(size_t(l.w) * l.h, 0);
    int64_t n = 0;
    for (int y = 0; y < l.h; ++y)
      for (int x = 0; x < l.w; ++x)
        if (l.terrain(x, y) && l.code(x, y) == k && interior(l, x, y, k))
          mask[size_t(y) * l.w + x] = 1, ++n;
    if (n < 1000) continue;
    const double tb = highpass_std(Lb, l.w, l.h, mask, 7), tf = highpass_std(L, l.w, l.h, mask, 7);
    std::printf(", \"texture_interior_%s\": %.3f", kClassNames[size_t(k)].data(),
                tb > 0 ? tf / tb : 0.0);
  }
}

// Each class's CIELAB mean colour in the painting, as hue and chroma.
void print_class_colours(const Layers& l) {
  for (int k = 1; k < kClassCount; ++k) {
    double a = 0, b = 0;
    int64_t n = 0;
    for (int y = 0; y < l.h; ++y)
      for (int x = 0; x < l.w; ++x)
        if (l.terrain(x, y) && l.code(x, y) == k) {
          const auto c = lab(l.fin.at(x, y, 0), l.fin.at(x, y, 1), l.fin.at(x, y, 2));
          a += c[1], b += c[2], ++n;
        }
    if (n < 1000) continue;
    a /= double(n), b /= double(n);
    double hue = std::atan2(b, a) * 180 / 3.14159265358979;
    if (hue < 0) hue += 360;
    std::printf(", \"colour_%s\": [%.1f, %.2f]", kClassNames[size_t(k)].data(), hue,
                std::hypot(a, b));
  }
}

// The mean b* of snow in shade (bluish: negative).
void print_snow_shade(const Layers& l) {
  double b_sum = 0;
  int64_t b_n = 0;
  for (int y = 0; y < l.h; ++y)
    for (int x = 0; x < l.w; ++x)
      if (l.terrain(x, y) && l.code(x, y) == int(Class::snow) && l.shade.at(x, y) < 0.5f) {
        b_sum += lab(l.fin.at(x, y, 0), l.fin.at(x, y, 1), l.fin.at(x, y, 2))[2];
        ++b_n;
      }
  if (b_n >= 100) std::printf(", \"snow_shade_b\": %.2f", b_sum / double(b_n));
}

// Posterised grass (and shrub): steps between neighbours of one class and light/shade set,
// away from the shore line.
void print_hard_edges(const Layers& l, int k) {
  int64_t g_n = 0, g_hard = 0;
  auto shore = [&](int x, int y) {
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        const int xx = std::clamp(x + dx, 0, l.w - 1), yy = std::clamp(y + dy, 0, l.h - 1);
        if (l.terrain(xx, yy) && l.code(xx, yy) == int(Class::water)) return true;
      }
    return false;
  };
  auto open = [&](int x, int y) { return l.terrain(x, y) && l.code(x, y) == k && !shore(x, y); };
  for (int y = 0; y + 1 < l.h; ++y)
    for (int x = 0; x + 1 < l.w; ++x) {
      if (!open(x, y)) continue;
      ++g_n;
      const auto a = lab(l.base.at(x, y, 0), l.base.at(x, y, 1), l.base.at(x, y, 2));
      bool hard = false;
      for (auto [xx, yy] : {std::pair{x + 1, y}, std::pair{x, y + 1}}) {
        if (!open(xx, yy) || (l.shade.at(x, y) < 0.5f) != (l.shade.at(xx, yy) < 0.5f)) continue;
        const auto b = lab(l.base.at(xx, yy, 0), l.base.at(xx, yy, 1), l.base.at(xx, yy, 2));
        hard |= std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) > 3;
      }
      g_hard += hard;
    }
  if (g_n >= 1000)
    std::printf(", \"%s_hard_edges\": %.4f", kClassNames[size_t(k)].data(),
                double(g_hard) / double(g_n));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: panomap_figures LAYERS_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  Layers l;
  l.depth = read(dir + "/depth.tif");
  l.cls = read(dir + "/class.tif");
  l.fin = read(dir + "/final.png");
  l.base = read(dir + "/base.png");
  l.shade = read(dir + "/shade.png");  // 80/255 in shade, 1 in light, 0 sky
  l.base_on_sky = over(l.base, read(dir + "/sky.png"));
  l.w = l.depth.w;
  l.h = l.depth.h;
  const std::vector<int> top = terrain_tops(l);
  const std::vector<double> L = lightness(l.fin);
  double terrain = 0;
  const double contrast = far_near_contrast(l, L, terrain);
  std::printf(
      "{\"frame_fill\": %.3f, \"horizon_delta_e\": %.2f, \"far_near_contrast\": %.3f, "
      "\"terrain_share\": %.3f",
      frame_fill(l, top), horizon_delta_e(l, top), contrast, terrain);
  const std::vector<double> Lb = lightness(l.base_on_sky);
  print_textures(l, L, Lb);
  print_interior_textures(l, L, Lb);
  print_class_colours(l);
  print_snow_shade(l);
  for (int k : {int(Class::grass), int(Class::shrub)}) print_hard_edges(l, k);
  std::printf("}\n");
  return 0;
}
