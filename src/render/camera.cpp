#include "render/camera.h"

namespace panomap {

Camera scaled_camera(const Camera& camera, int width, int height) {
  const double sx = double(width) / camera.width;
  Camera c = camera;
  c.width = width;
  c.height = height;
  c.focal_px *= sx;
  c.cx *= sx;
  c.cy *= sx;
  c.x0 = c.y0 = 0;
  return c;
}

}  // namespace panomap
