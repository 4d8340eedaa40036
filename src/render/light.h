// Directional light, and its automatic choice (principle 7, Imhof 1982, Haeberling 2004).
#pragma once
#include <optional>

#include "core/vec.h"

namespace panomap {

struct Light {
  double azimuth_deg = 225;  // compass direction the light comes from
  double altitude_deg = 35;  // above the horizon
  Vec3d direction() const {  // unit vector towards the light
    double a = deg2rad(azimuth_deg), h = deg2rad(altitude_deg);
    return {std::sin(a) * std::cos(h), std::cos(a) * std::cos(h), std::sin(h)};
  }
};

struct LightOptions {
  std::optional<double> azimuth_deg;   // auto when unset
  std::optional<double> altitude_deg;  // auto when unset
  double target_shade = 0.28;          // wanted share of terrain pixels in shade
};

}  // namespace panomap
