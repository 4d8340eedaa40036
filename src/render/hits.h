// The G-buffer's primary and shadow rays (paper §4.1), internal to render/: one pass that
// traces both per 4x4 packet, and the shadow rays alone for kept hits under another light
// (issue 41).
#pragma once
#include <embree3/rtcore.h>

#include "render/camera.h"
#include "render/gbuffer.h"
#include "render/scene.h"
#include "terrain/surface.h"

namespace panomap {

constexpr int kTile = 4;  // 4x4 pixel packets for rtcIntersect16

// Lane k of a 16-wide ray packet.
void set_ray(RTCRay16& r, int k, Vec3 o, Vec3 d, float tfar);

GBuffer empty_gbuffer(int W, int H, double focal_px, bool normals);

// Primary rays in 4x4 packets, every channel of each hit, and the shadow rays of the packet's
// lit hits. `geometric`, if given, gets each hit's geometric normal, turned towards the eye
// (what a shadow ray starts along).
void primary_pass(const TerrainScene& scene, const Surface& s, const Camera& cam, Vec3 L,
                  GBuffer& g, Image<Vec2>& grid_hit, Image<Vec3>* geometric);

// The luminance n.l and the shade flag of primary hits recorded under another light: the very
// values, and the very shadow rays in the same packets, that primary_pass() gives with L.
void shadow_pass(const TerrainScene& scene, const Camera& cam, Vec3 L, const Image<Vec3>& geometric,
                 GBuffer& g);

}  // namespace panomap
