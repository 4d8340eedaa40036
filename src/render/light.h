// The directional light the shadow rays are cast towards (paper §4.1). Plain data; view/
// chooses its values (principle 7).
#pragma once
#include <cmath>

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

}  // namespace panomap
