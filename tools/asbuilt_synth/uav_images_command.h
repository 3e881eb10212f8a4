// `asbuilt-synth uav-images`: build a precast scene, fly a plan over it and
// write the photo set (JPEG + EXIF GPS), cameras.json and truth.json.
//
//   asbuilt-synth uav-images --scene precast --plan orbit --images 40 --out DIR
#pragma once

namespace asbuilt::tools {

// Parses argv (argv[0] is "uav-images") and runs; the process exit code:
// 0 done, 2 bad option, 1 other failures.
int UavImagesMain(int argc, char** argv);

}  // namespace asbuilt::tools
