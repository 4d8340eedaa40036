#include "view/light.h"

#include <cmath>
#include <vector>

#include "render/render.h"

namespace panomap {

Vec2 light_in_picture(const Light& light, const Camera& camera) {
  const Vec2 d = camera.project_direction(camera.target, light.direction());
  const float l = length(d);
  return l > 1e-9f ? d * (1.0f / l) : Vec2{0, 0};
}

namespace {

// Dominant gradient direction of the plan gradients (structure tensor), as a compass azimuth,
// and how dominant it is (0: none, 1: all slopes one way). Ridges and valleys run across it.
void dominant_gradient(const Surface& s, double& azimuth_deg, double& anisotropy) {
  double jxx = 0, jxy = 0, jyy = 0;
  for (size_t k = 0; k < s.gradient.size(); k += 7) {
    double gx = s.gradient[k].x, gy = s.gradient[k].y;
    jxx += gx * gx;
    jxy += gx * gy;
    jyy += gy * gy;
  }
  const double grad_angle = 0.5 * std::atan2(2 * jxy, jxx - jyy);  // from +x (east)
  azimuth_deg = 90 - rad2deg(grad_angle);
  anisotropy = std::sqrt((jxx - jyy) * (jxx - jyy) + 4 * jxy * jxy) / std::max(1e-12, jxx + jyy);
}

// The camera at a 192-pixel-wide probe resolution, same view.
Camera probe_camera(const Camera& camera) {
  const int pw = 192;
  return scaled_camera(camera, pw,
                       std::max(16, int(std::lround(double(camera.height) * pw / camera.width))));
}

}  // namespace

LightChoice choose_light(const TerrainScene& scene, const Surface& s, const Camera& camera,
                         const LightOptions& o) {
  double grad_az = 0, anisotropy = 0;
  dominant_gradient(s, grad_az, anisotropy);
  // Low-resolution probe: primary hits once, then one shadow ray per candidate light.
  const std::vector<SurfaceHit> hits = probe_hits(scene, s, probe_camera(camera));
  std::vector<double> azimuths, altitudes;
  if (o.azimuth_deg)
    azimuths = {*o.azimuth_deg};
  else
    // Front-left of the viewer: from the left (-90) turning towards the viewer's side, which
    // lights the slopes that face the viewer and keeps a share of them in shade.
    for (double phi : {0.0, 15.0, 30.0, 45.0, 60.0})
      azimuths.push_back(std::fmod(camera.heading_deg - 90 - phi + 720, 360));
  if (o.altitude_deg)
    altitudes = {*o.altitude_deg};
  else
    altitudes = {20, 30, 40, 50};

  std::vector<Light> lights;
  for (double az : azimuths)
    for (double alt : altitudes) lights.push_back(Light{az, alt});
  const std::vector<double> shade = probe_shade(scene, hits, camera.eye, lights);
  LightChoice best;
  double best_score = 1e300;
  for (size_t k = 0; k < lights.size(); ++k) {
    const Light& l = lights[k];
    const double sf = shade[k];
    // Imhof: diagonal to the dominant direction, weighted by how dominant it is.
    const double diag =
        std::abs(std::cos(2 * deg2rad(l.azimuth_deg - grad_az))) * std::min(1.0, 4 * anisotropy);
    const double score =
        std::abs(sf - o.target_shade) / std::max(0.05, o.target_shade) + 0.5 * diag;
    if (score < best_score) {
      best_score = score;
      best = {l, sf};
    }
  }
  return best;
}

void declare_keys(Keys& keys, LightOptions& o) {
  // light (principle 7)
  keys.real_auto(
      "light.azimuth_deg", o.azimuth_deg, -360, 360, "deg", "3.1",
      "compass direction the light comes from; auto = front-left, diagonal to the ridges");
  keys.real_auto("light.altitude_deg", o.altitude_deg, 1, 90, "deg", "3.1",
                 "light elevation above the horizon; auto = balance light and shade");
  keys.real("light.target_shade", o.target_shade, 0.02, 0.9, "", "3.1",
            "share of terrain in shade the automatic light aims at");
}

}  // namespace panomap
