// The camera path of a fly-through (issue 19): a TOML file with `fps = N` and `[[keyframe]]`
// tables, each with `time_s` and any of the animatable camera.* and light.* keys. A key a
// keyframe leaves out takes the still render's automatic value there; keys are interpolated
// by Catmull-Rom splines through the keyframes (non-uniform in time).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "view/camera.h"
#include "view/light.h"

namespace panomap {

// The animatable keys, in this order.
enum class PathKey { heading, tilt, fov, distance, light_azimuth, light_altitude };
constexpr int kPathKeys = 6;
constexpr std::array<const char*, kPathKeys> kPathKeyNames{
    "camera.heading_deg", "camera.tilt_deg",   "camera.fov_deg",
    "camera.distance_m",  "light.azimuth_deg", "light.altitude_deg"};

struct Keyframe {
  double time_s = 0;
  std::array<double, kPathKeys> value{};
  std::array<bool, kPathKeys> set{};  // given in the file; else the still's automatic value
};

struct CameraPath {
  double fps = 24;
  std::vector<Keyframe> keyframes;  // times strictly increasing; at least one
};

// Reads and checks a path file; an InputError naming the file, the line and the key.
CameraPath read_camera_path(const std::string& path);

// The frame times: every 1/fps from the first keyframe to the last, both included.
std::vector<double> frame_times(const CameraPath& path);

// A frame's view: the keys at time t (the still's values where a keyframe leaves one out).
struct PathView {
  Camera camera;
  Light light;
};
PathView view_at(const CameraPath& path, double t, const Camera& still, const Light& still_light);

// The keys' values of the still render: its automatic camera and light.
std::array<double, kPathKeys> still_values(const Camera& still, const Light& light);

}  // namespace panomap
