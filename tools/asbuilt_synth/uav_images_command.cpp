#include "tools/asbuilt_synth/uav_images_command.h"
#include "tools/asbuilt_synth/command_exit.h"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>

#include "core/synth/precast_yard_scene.h"
#include "core/synth/uav_image_set.h"

namespace asbuilt::tools {

namespace {

using namespace asbuilt::synth;

struct UavImagesArgs {
  std::string scene = "precast";
  std::string plan = "orbit";  // orbit | grid | combined
  int images = 24;             // orbit photos
  std::string out;
  uint64_t seed = 1;
  int beams = 0, bent_caps = 1, clutter = 8;
  int width = 1600, height = 1200;
  double focal_mm = 8.8, sensor_mm = 13.2, k1 = 0.0, k2 = 0.0;
  double pitch_deg = -45.0, distance_scale = 1.0;
  double forward_overlap = 0.75, side_overlap = 0.70;
  std::string gps = "rtk";  // rtk | plain | exact | none
  double gps_h_sigma = -1.0, gps_v_sigma = -1.0;  // < 0: the preset's
  std::string site = "31.2304,121.4737,12";
  int spp = 4, quality = 92, threads = 0;
  double texture_contrast = 1.0;
};

Result<GeodeticPosition> ParseSite(const std::string& text) {
  GeodeticPosition g;
  std::istringstream in(text);
  char c1 = 0, c2 = 0;
  if (!(in >> g.latitude_deg >> c1 >> g.longitude_deg >> c2 >> g.height_m) || c1 != ',' || c2 != ',' || !in.eof()) {
    return MakeError(ErrorCode::kInvalidArgument, "--site: expected lat,lon,height (got '" + text + "')");
  }
  return g;
}

Result<UavImageSetOptions> SetOptions(const UavImagesArgs& a) {
  UavImageSetOptions o;
  o.camera.width_px = a.width;
  o.camera.height_px = a.height;
  o.camera.focal_length_mm = a.focal_mm;
  o.camera.sensor_width_mm = a.sensor_mm;
  o.camera.k1 = a.k1;
  o.camera.k2 = a.k2;
  o.render.samples_per_pixel = a.spp;
  o.render.threads = a.threads;
  o.render.texture_contrast = a.texture_contrast;
  o.jpeg_quality = a.quality;
  if (a.gps == "rtk") {
    o.gps = GpsNoiseOptions::Rtk();
  } else if (a.gps == "plain") {
    o.gps = GpsNoiseOptions::Plain();
  } else if (a.gps == "exact") {
    o.gps = GpsNoiseOptions::Exact();
  } else if (a.gps == "none") {
    o.write_gps = false;
  } else {
    return MakeError(ErrorCode::kInvalidArgument, "--gps: '" + a.gps + "' is not rtk, plain, exact or none");
  }
  if (a.gps_h_sigma >= 0.0) o.gps.horizontal_sigma_m = a.gps_h_sigma;
  if (a.gps_v_sigma >= 0.0) o.gps.vertical_sigma_m = a.gps_v_sigma;
  auto site = ParseSite(a.site);
  if (!site.ok()) return site.error();
  o.site_origin = *site;
  return o;
}

Result<SubjectPlanOptions> PlanOptions(const UavImagesArgs& a) {
  SubjectPlanOptions p;
  if (a.plan == "orbit") {
    p.kind = PlanKind::kOrbit;
  } else if (a.plan == "grid") {
    p.kind = PlanKind::kGrid;
  } else if (a.plan == "combined") {
    p.kind = PlanKind::kCombined;
  } else {
    return MakeError(ErrorCode::kInvalidArgument, "--plan: '" + a.plan + "' is not orbit, grid or combined");
  }
  p.orbit_count = a.images;
  p.orbit_pitch_deg = a.pitch_deg;
  p.distance_scale = a.distance_scale;
  p.forward_overlap = a.forward_overlap;
  p.side_overlap = a.side_overlap;
  return p;
}

Status Run(const UavImagesArgs& a) {
  if (a.scene != "precast" && a.scene != "precast-yard") {
    return MakeError(ErrorCode::kInvalidArgument, "--scene: '" + a.scene + "' is not precast (the photo sets fly precast yards)");
  }
  auto options = SetOptions(a);
  if (!options.ok()) return options.error();
  auto plan_options = PlanOptions(a);
  if (!plan_options.ok()) return plan_options.error();
  PrecastYardOptions yard;  // origin (0, 0, 0): truth.json is in the ENU frame of the site
  yard.beams = a.beams;
  yard.bent_caps = a.bent_caps;
  yard.clutter = a.clutter;
  auto scene = BuildPrecastYard(yard, a.seed);
  if (!scene.ok()) return scene.error();
  auto plan = PlanAroundSubject(*scene, *plan_options, options->camera);
  if (!plan.ok()) return plan.error();
  const auto start = std::chrono::steady_clock::now();
  auto set = RenderUavImageSet(*scene, *plan, *options, a.out, a.seed);
  if (!set.ok()) return set.error();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double megapixels = 1e-6 * a.width * a.height;
  std::printf("scene %s, seed %llu: %zu objects\n", scene->name().c_str(), static_cast<unsigned long long>(a.seed),
              scene->objects().size());
  std::printf("plan %s: %zu photos of %dx%d (%.2f MP), %d samples/pixel\n", a.plan.c_str(), set->images.size(),
              a.width, a.height, megapixels, a.spp);
  std::printf("gps %s: sigma %.3f m horizontal, %.3f m vertical, site %.7f,%.7f,%.3f\n", a.gps.c_str(),
              set->gps.horizontal_sigma_m, set->gps.vertical_sigma_m, set->site_origin.latitude_deg,
              set->site_origin.longitude_deg, set->site_origin.height_m);
  std::printf("rendered in %.2f s (%.2f photos/s, %.2f MP/s)\n", seconds, set->images.size() / seconds,
              set->images.size() * megapixels / seconds);
  std::printf("wrote %s/images/, %s/cameras.json, %s/truth.json\n", a.out.c_str(), a.out.c_str(), a.out.c_str());
  return Status::Ok();
}

}  // namespace

int UavImagesMain(int argc, char** argv) {
  CLI::App app{"asbuilt-synth uav-images: a synthetic UAV photo set (JPEG + EXIF GPS) with its truth"};
  UavImagesArgs a;
  app.add_option("--scene", a.scene, "precast")->capture_default_str();
  app.add_option("--plan", a.plan, "orbit | grid | combined (orbit + nadir grid)")->capture_default_str();
  app.add_option("--images", a.images, "photos on the orbit (the grid's count follows from the overlap)")->capture_default_str();
  app.add_option("--out", a.out, "output folder")->required();
  app.add_option("--seed", a.seed, "scene, texture and GPS noise seed")->capture_default_str();
  app.add_option("--beams", a.beams, "precast: trapezoid girders")->capture_default_str();
  app.add_option("--bent-caps", a.bent_caps, "precast: bent caps")->capture_default_str();
  app.add_option("--clutter", a.clutter, "precast: crates, dunnage, drums and cones around the components")->capture_default_str();
  app.add_option("--width", a.width, "image width, px")->capture_default_str();
  app.add_option("--height", a.height, "image height, px")->capture_default_str();
  app.add_option("--focal-mm", a.focal_mm, "lens focal length")->capture_default_str();
  app.add_option("--sensor-mm", a.sensor_mm, "sensor width")->capture_default_str();
  app.add_option("--k1", a.k1, "radial distortion k1 (COLMAP RADIAL)")->capture_default_str();
  app.add_option("--k2", a.k2, "radial distortion k2")->capture_default_str();
  app.add_option("--pitch-deg", a.pitch_deg, "orbit view angle below the horizon (negative)")->capture_default_str();
  app.add_option("--distance-scale", a.distance_scale, "x the automatic distance to the subject")->capture_default_str();
  app.add_option("--forward-overlap", a.forward_overlap, "grid: along the lines")->capture_default_str();
  app.add_option("--side-overlap", a.side_overlap, "grid: between lines")->capture_default_str();
  app.add_option("--gps", a.gps, "rtk (2 cm / 3 cm) | plain (2 m / 4 m) | exact | none (no GPS tags)")->capture_default_str();
  app.add_option("--gps-h-sigma", a.gps_h_sigma, "horizontal GPS sigma per axis, m (overrides the preset)");
  app.add_option("--gps-v-sigma", a.gps_v_sigma, "vertical GPS sigma, m (overrides the preset)");
  app.add_option("--site", a.site, "lat,lon,height of the scene's local origin (WGS 84)")->capture_default_str();
  app.add_option("--spp", a.spp, "samples per pixel: 1, 4, 9, 16")->capture_default_str();
  app.add_option("--texture-contrast", a.texture_contrast, "1 rich texture, < 1 weaker (real concrete), 0 flat")->capture_default_str();
  app.add_option("--quality", a.quality, "JPEG quality")->capture_default_str();
  app.add_option("--threads", a.threads, "0 = all cores")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return CommandExitCode(Run(a));
}

}  // namespace asbuilt::tools
