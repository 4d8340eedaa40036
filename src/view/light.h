// Directional light, and its automatic choice (principle 7, Imhof 1982, Haeberling 2004).
#pragma once
#include <optional>

#include "core/keys.h"
#include "core/vec.h"
#include "render/light.h"

namespace panomap {

struct LightOptions {
  std::optional<double> azimuth_deg;   // auto when unset
  std::optional<double> altitude_deg;  // auto when unset
  double target_shade = 0.28;          // wanted share of terrain pixels in shade
};

class TerrainScene;
struct Surface;
struct Camera;

// Principle 7 and Imhof: from the front-left, diagonal to the dominant ridge direction, with a
// good balance of light and shade as seen from the camera (probed at low resolution).
struct LightChoice {
  Light light;
  double shade_fraction = 0;  // of the probe
};
LightChoice choose_light(const TerrainScene& scene, const Surface& surface, const Camera& camera,
                         const LightOptions& options);

// The light's direction in the picture: the unit image-plane direction (y down) towards the
// light, at the camera's target, so every tile of a picture gets the same one. {0, 0} when
// the light lies along the line of sight. What the strokes' lit rims read (§3.2, §4.3).
Vec2 light_in_picture(const Light& light, const Camera& camera);

// Scene keys of the light (light.*).
void declare_keys(Keys& keys, LightOptions& o);

}  // namespace panomap
