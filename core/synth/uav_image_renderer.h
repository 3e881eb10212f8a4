// Renders a photo of a synthetic scene: rays cast into the scene's BVH
// through every pixel of a PinholeCamera (several stratified samples per
// pixel, fixed per pixel, for anti-aliasing), procedural solid textures
// by material (procedural_texture.h), Lambert shading under a sun with
// cast shadows plus ambient sky light, and a sky gradient where a ray hits
// nothing. Optionally the ground plane continues beyond the scene's
// ground object to the horizon (same texture, no object), so oblique
// photos do not see the edge of the world.
//
// Rows are rendered in parallel; the image is a pure function of the
// scene, the camera, the options and the seed (not of the thread count).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/synth/uav_camera.h"

namespace asbuilt::synth {

class Scene;

struct UavRenderOptions {
  int samples_per_pixel = 4;  // 1 (pixel centre), 4, 9 or 16 (n x n strata)
  // Towards the sun (need not be unit); its z must be > 0.
  Eigen::Vector3d sun_direction = Eigen::Vector3d(0.45, -0.35, 0.82);
  double sun_intensity = 0.7;  // > 0
  double ambient = 0.3;        // sky light on every surface, >= 0
  bool shadows = true;
  // Scales the texture's departure from the material colour: 1 as designed
  // (rich enough for SIFT), < 1 towards the weakly textured concrete real
  // photos show, 0 flat colours (structure from motion should fail). [0, 2].
  double texture_contrast = 1.0;
  bool infinite_ground = true;  // continue z = ground_z beyond the ground object
  bool depth_and_ids = false;   // also fill RenderedImage::depth and object_ids (pixel centres)
  int threads = 0;              // 0: all cores
};

struct RenderedImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // 8-bit sRGB, row-major, 3 bytes a pixel, top row first
  // With depth_and_ids: per pixel, the z_cam of the surface the pixel
  // centre's ray hits (+inf for sky) and its object id (kNoObject for sky
  // and the ground beyond the scene).
  std::vector<float> depth;
  std::vector<int32_t> object_ids;
};

// kInvalidArgument naming the first bad option.
Status ValidateRenderOptions(const UavRenderOptions& options);

// kInvalidArgument for a bad option (named), a camera with no pixels, or a
// non-finite pose; kFailedPrecondition for a scene not finalised;
// kCancelled when progress asks to stop.
Result<RenderedImage> RenderUavImage(const Scene& scene, const PinholeCamera& camera,
                                     const UavRenderOptions& options, uint64_t seed,
                                     const Progress& progress = {});

}  // namespace asbuilt::synth
