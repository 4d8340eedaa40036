// Generates the brush images in brushes/ (run once; the PNGs are committed). Shapes follow
// the paper's Fig. 10 and 17: Berann's trees simple, elongated, a little fatter at the
// bottom; Niehues' evergreens spiky cones and his deciduous trees round crowns; cliff
// strokes long and tapered (Berann: varied, streaky; Niehues: simple, uniform).
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979;

// coverage(u, v) in [0,1] with u across, v down (both 0..1); tone(u, v) multiplies colour.
void write(const std::string& path, int w, int h, std::function<double(double, double)> cover,
           std::function<double(double, double)> tone) {
  std::vector<unsigned char> px(size_t(w) * h * 4);
  const int ss = 4;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double a = 0, t = 0;
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          double u = (x + (sx + 0.5) / ss) / w, v = (y + (sy + 0.5) / ss) / h;
          double c = std::clamp(cover(u, v), 0.0, 1.0);
          a += c;
          t += c * tone(u, v);
        }
      a /= ss * ss;
      double tt = a > 0 ? t / (ss * ss) / a : 1;
      unsigned char g = (unsigned char)std::lround(std::clamp(tt, 0.0, 1.0) * 255);
      unsigned char* p = &px[(size_t(y) * w + x) * 4];
      p[0] = p[1] = p[2] = g;
      p[3] = (unsigned char)std::lround(a * 255);
    }
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  spec.attribute("oiio:UnassociatedAlpha", 1);  // grey tone and alpha stored independently
  if (!out || !out->open(path, spec)) {
    std::fprintf(stderr, "make_brushes: cannot write %s (does its folder exist?)\n", path.c_str());
    std::exit(2);
  }
  out->write_image(OIIO::TypeDesc::UINT8, px.data());
  out->close();
  std::printf("%s\n", path.c_str());
}

double smooth(double e, double x) {
  return std::clamp(0.5 + x / e, 0.0, 1.0);
}

// Left-lit volume: lighter on the left, darker on the right and towards the bottom.
double lit(double u, double v) {
  return 1.0 - 0.35 * u - 0.15 * v;
}

void tree_brushes(const std::string& dir) {
  // Berann trees: elongated, fatter at the bottom, rounded top.
  for (int k = 0; k < 3; ++k) {
    double fat = 0.42 + 0.05 * k, lean = (k - 1) * 0.03;
    write(
        dir + "/berann/tree_" + std::to_string(k + 1) + ".png", 16, 40,
        [=](double u, double v) {
          double half =
              fat * std::pow(std::sin(std::min(1.0, v * 1.15) * kPi / 2), 0.8) * (0.75 + 0.25 * v);
          double d = half - std::abs(u - 0.5 - lean * (1 - v));
          return smooth(0.06, d) * smooth(0.04, 0.97 - v);
        },
        lit);
  }
  // Niehues evergreens: spiky cones.
  for (int k = 0; k < 3; ++k) {
    write(
        dir + "/niehues/evergreen_" + std::to_string(k + 1) + ".png", 16, 40,
        [=](double u, double v) {
          double tiers = 4 + k;
          double saw = std::fmod(v * tiers, 1.0);
          double half = 0.46 * v * (0.7 + 0.3 * saw);
          return smooth(0.05, half - std::abs(u - 0.5)) * smooth(0.04, 0.96 - v);
        },
        lit);
  }
  // Niehues deciduous: round crowns on a short trunk.
  for (int k = 0; k < 3; ++k) {
    write(
        dir + "/niehues/deciduous_" + std::to_string(k + 1) + ".png", 20, 26,
        [=](double u, double v) {
          double cy = 0.40, r = 0.36 + 0.03 * k;
          double bump = 0.03 * std::sin(std::atan2(v - cy, u - 0.5) * (5 + k));
          double crown = r + bump - std::hypot((u - 0.5) * 1.0, (v - cy) * 0.8);
          double trunk = std::min(0.06 - std::abs(u - 0.5), 0.98 - v) * (v > 0.6 ? 1 : -1);
          return std::max(smooth(0.05, crown), smooth(0.03, trunk));
        },
        lit);
  }
}

// Bushes (issue 45's stipple on dry ground): low rounded dabs, wider than tall, flat at the
// foot, lit from the left as the trees; Niehues' a little lumpier.
void bush_brushes(const std::string& dir) {
  for (const char* style : {"berann", "niehues"})
    for (int k = 0; k < 2; ++k) {
      const bool niehues = style[0] == 'n';
      write(
          dir + "/" + style + "/bush_" + std::to_string(k + 1) + ".png", 16, 11,
          [=](double u, double v) {
            const double bump =
                (niehues ? 0.05 : 0.025) * std::sin(std::atan2(v - 0.7, u - 0.5) * (4 + k) + k);
            const double r = 0.46 + bump - std::hypot(u - 0.5, (v - 0.72) * 1.25);
            return smooth(0.06, r) * smooth(0.05, 0.97 - v);
          },
          lit);
    }
}

// The tone gives each stroke a core and an edge (issue "Brushwork that reads"): the paint pools
// along both edges, darker there, with streaks of drier paint along the core. A rim on both
// sides is what one vector path can carry too (its fill and its stroke), so SVG and PDF keep it.
std::function<double(double, double)> rimmed(std::function<double(double, double)> cover,
                                             double rim, double dark,
                                             std::function<double(double, double)> streak) {
  return [=](double u, double v) {
    const bool edge = cover(u, v - rim) < 0.5 || cover(u, v + rim) < 0.5;
    return (edge ? dark : 1.0) * streak(u, v);
  };
}

// Cliff strokes: length along u, width along v. Berann: tapered, streaky, varied.
void cliff_brushes(const std::string& dir) {
  for (int k = 0; k < 3; ++k) {
    auto cover = [=](double u, double v) {
      // Full width over most of the length, tapering at the ends (more on brush 3). The body
      // is opaque, as the snow's: a translucent one let the smooth base show through and
      // halved the strokes' contrast.
      double taper = std::pow(std::sin(kPi * u), 0.2 + 0.1 * k) * (1 - 0.1 * k * u);
      return smooth(0.05, taper * 0.5 - std::abs(v - 0.5));
    };
    // A faint streak of drier paint along the core. (Stronger streaks and grain, in the tone
    // or the alpha, are what one vector path cannot carry: the SVG would drift from the PNG.)
    auto streak = [=](double u, double v) {
      return std::min(1.0, 0.95 + 0.05 * std::sin(v * 31 + k * 2.3) * std::sin(u * 5 + k));
    };
    write(dir + "/berann/cliff_" + std::to_string(k + 1) + ".png", 128, 16, cover,
          rimmed(cover, 0.2, 0.5, streak));
  }
  // Niehues cliff strokes: simple, uniform lines with a crisp darker edge.
  for (int k = 0; k < 2; ++k) {
    auto cover = [=](double u, double v) {
      double taper = std::min(1.0, std::min(u, 1 - u) * (6 + 4 * k));
      return smooth(0.06, taper * 0.48 - std::abs(v - 0.5));
    };
    write(dir + "/niehues/cliff_" + std::to_string(k + 1) + ".png", 128, 16, cover,
          rimmed(cover, 0.2, 0.45, [](double, double) { return 1.0; }));
  }
}

// Snow strokes: soft, broad, feathered, with a shaded edge that models the snow.
void snow_brushes(const std::string& dir) {
  for (int k = 0; k < 2; ++k) {
    auto cover = [=](double u, double v) {
      double taper = std::pow(std::sin(kPi * u), 0.3);
      // Opaque within the feathered edge, the paint's unevenness in the tone: at a preview's
      // width of a pixel or two, a translucent body let the smooth base show through and
      // halved the strokes' contrast.
      return smooth(0.1, taper * 0.5 - std::abs(v - 0.5));
    };
    auto uneven = [=](double u, double) { return 0.96 + 0.04 * std::sin(u * 13 + k * 2.1); };
    write(dir + "/snow_" + std::to_string(k + 1) + ".png", 128, 16, cover,
          rimmed(cover, 0.2, 0.76, uneven));
    // Niehues: the same stroke with a crisper, darker edge, as his cliff lines.
    write(dir + "/niehues/snow_" + std::to_string(k + 1) + ".png", 128, 16, cover,
          rimmed(cover, 0.2, 0.6, uneven));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "brushes";
  tree_brushes(dir);
  bush_brushes(dir);
  cliff_brushes(dir);
  snow_brushes(dir);
  return 0;
}
