// asbuilt-synth: generate a synthetic scene, scan it (terrestrial laser
// scanner or UAV photogrammetry), and write the cloud plus its ground truth.
//
//   asbuilt-synth --scene pipe-rack --scanner tls --seed 7 --out rack.ply --truth rack.json
//   asbuilt-synth --scene precast --scanner uav --density 2000 --origin 500000,4000000,100 --out yard.las
//   asbuilt-synth uav-images --plan orbit --images 40 --out photos/   (uav_images_command.h)
//   asbuilt-synth mep-ceiling --out floor/ --points 2000000           (mep_ceiling_command.h)
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <string_view>

#include "tools/asbuilt_synth/mep_ceiling_command.h"
#include "tools/asbuilt_synth/command_exit.h"
#include "tools/asbuilt_synth/synth_command.h"
#include "tools/asbuilt_synth/uav_images_command.h"

int main(int argc, char** argv) {
  using asbuilt::tools::SynthArgs;
  spdlog::set_default_logger(spdlog::stderr_color_mt("asbuilt-synth"));
  if (argc > 1 && std::string_view(argv[1]) == "uav-images") return asbuilt::tools::UavImagesMain(argc - 1, argv + 1);
  if (argc > 1 && std::string_view(argv[1]) == "mep-ceiling") return asbuilt::tools::MepCeilingMain(argc - 1, argv + 1);
  CLI::App app{"asbuilt-synth: synthetic scenes with ground truth for testing AsBuilt"};
  SynthArgs a;
  app.add_option("--scene", a.scene, "pipe-rack | precast")->capture_default_str();
  app.add_option("--scanner", a.scanner, "tls | uav")->capture_default_str();
  app.add_option("--seed", a.seed, "random seed (same seed, same output)")->capture_default_str();
  app.add_option("--out", a.out, "output cloud (.ply .pcd .las .xyz ...)")->required();
  app.add_option("--truth", a.truth, "ground-truth JSON to write");
  app.add_option("--origin", a.origin, "global x,y,z of the scene frame, e.g. 500000,4000000,100")->capture_default_str();
  app.add_option("--stations", a.stations, "tls: number of stations (0: the scene's defaults)")->capture_default_str();
  app.add_option("--step-deg", a.step_deg, "tls: angular step, both axes")->capture_default_str();
  app.add_option("--range-noise-mm", a.range_noise_mm, "tls: range noise sigma")->capture_default_str();
  app.add_option("--noise-mm", a.noise_mm, "uav: position noise sigma")->capture_default_str();
  app.add_option("--density", a.density, "uav: samples per m^2 before visibility")->capture_default_str();
  app.add_option("--outliers", a.outliers, "fraction of outlier points (default: tls 0.0005, uav 0)");
  app.add_option("--pipes", a.pipes, "pipe-rack: pipes on the first level")->capture_default_str();
  app.add_option("--levels", a.levels, "pipe-rack: 1 or 2")->capture_default_str();
  app.add_option("--walls", a.walls, "pipe-rack: 0, 1 or 2")->capture_default_str();
  app.add_option("--length", a.length_m, "pipe-rack: rack length in m")->capture_default_str();
  app.add_option("--standard", a.standard, "pipe-rack: catalog standard (ASME B36.10M, EN 10220)")->capture_default_str();
  app.add_option("--beams", a.beams, "precast: trapezoid girders")->capture_default_str();
  app.add_option("--bent-caps", a.bent_caps, "precast: bent caps")->capture_default_str();
  app.add_flag("--normals", a.normals, "write the true surface normals");
  app.add_flag("--part-ids", a.part_ids, "write a part_id field (face of the object)");
  app.add_flag("--colors", a.colors, "tls: material colours (uav always has them)");
  app.add_option("--threads", a.threads, "0 = all cores")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  return asbuilt::tools::CommandExitCode(asbuilt::tools::RunSynth(a));
}
