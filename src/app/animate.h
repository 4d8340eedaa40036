// Fly-throughs (issue 19): `panomap animate`, frames along a camera path whose strokes stay on
// the terrain. The scene, BVH and AO are built once; light, tone cuts, depth normalisation and
// the fall lines' elevation ranges are fixed for the whole path from its middle frame, so
// nothing pumps.
#pragma once
#include <string>

#include "app/pipeline.h"

namespace panomap {

struct AnimateRequest {
  RenderRequest render;      // DEM, style, size, seed, threads, --stats, --quiet
  std::string path;          // --path PATH.toml
  std::string frames_dir;    // -o DIR: frame_0000.png, ...
  std::string video;         // --video OUT.mp4 (ffmpeg); empty = none
  bool image_space = false;  // each frame painted as a still, for comparison
};

Report animate(const AnimateRequest& request);

}  // namespace panomap
