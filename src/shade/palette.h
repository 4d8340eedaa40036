// Twelve colours per class (paper §4.2): {light, shade} x {light, medium, dark tone} x
// {foreground, background}. The same shape serves base colours and stroke colours (§4.3).
#pragma once
#include <algorithm>
#include <array>

#include "core/color.h"

namespace panomap {

enum Tone : uint8_t { kLight = 0, kMedium = 1, kDark = 2, kNoTone = 255 };

struct Palette {
  // [in shade][tone][far]
  std::array<std::array<std::array<Rgb, 2>, 3>, 2> c{};

  // The tone's colour, blended near-to-far by the normalised distance t01.
  Rgb at(bool shade, int tone, float t01) const {
    const auto& pair = c[shade ? 1 : 0][size_t(tone)];
    return mix(pair[0], pair[1], t01);
  }
  // "The closest darker colour" (§4.3), read as in notes §1.8: the next darker of the six
  // distance-blended colours of this class by luminance; the darkest goes towards itself x0.8.
  Rgb next_darker(bool shade, int tone, float t01) const {
    const Rgb self = at(shade, tone, t01);
    const float ls = luminance(self);
    Rgb best = self * 0.8f;
    float best_l = -1;
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < 3; ++k) {
        Rgb o = at(s == 1, k, t01);
        float lo = luminance(o);
        if (lo < ls && lo > best_l) {
          best_l = lo;
          best = o;
        }
      }
    return best;
  }
};

// Aerial perspective (§4.2): towards grey and the haze (the sky's horizon colour) with the
// normalised distance. Base colours, trees and strokes all take it, so a far forest fades
// like the ground under it.
// On top of it, the horizon haze (issue "A finished panorama"; design notes §4): over the far
// part of the depth range the terrain dissolves into the haze, so far ranges flatten into pale
// blue, value and contrast alike, and the DEM's far edge is no cut against the sky. A
// smoothstep from `horizon_start` to the far end keeps nearer silhouettes crisp.
struct AerialOptions {
  double strength = 0.35;          // blend towards the haze colour at the far end
  double desaturation = 0.25;      // loss of saturation at the far end
  double horizon_start = 0.6;      // normalised distance where the horizon haze begins
  double horizon_strength = 0.65;  // its blend towards the haze at the far end
};

inline Rgb aerial(Rgb c, float t, const AerialOptions& a, Rgb haze) {
  const float grey = luminance(c);
  c = mix(c, Rgb{grey, grey, grey}, float(a.desaturation) * t);
  c = mix(c, haze, float(a.strength) * t);
  const float start = float(a.horizon_start);
  if (t <= start || a.horizon_strength <= 0) return c;
  const float u = std::min(1.0f, (t - start) / std::max(1e-6f, 1.0f - start));
  return mix(c, haze, float(a.horizon_strength) * u * u * (3 - 2 * u));
}

// The aerial perspective every layer takes, as the base defines it: its strength and the haze
// colour (the sky's horizon). Trees and strokes are handed it, so they fade like the ground.
struct Haze {
  AerialOptions aerial{0, 0};
  Rgb colour{};
};
inline Rgb aerial(Rgb c, float t, const Haze& h) {
  return aerial(c, t, h.aerial, h.colour);
}
// Aerial perspective is affine in the colour: split into the part a brush's tone scales and
// the constant lift (the haze a black brush takes), painted = colour x tone + lift fades the
// brush's shading with distance, not only its colour (§4.2).
struct HazedColour {
  Rgb color, lift;
};
inline HazedColour aerial_split(Rgb c, float t, const Haze& h) {
  const Rgb lift = aerial(Rgb{0, 0, 0}, t, h);
  return {aerial(c, t, h) - lift, lift};
}

}  // namespace panomap
