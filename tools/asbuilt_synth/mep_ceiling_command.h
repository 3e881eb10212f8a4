// `asbuilt-synth mep-ceiling`: generate a floor's MEP ceiling (design IFC, an
// as-built variant with deviations, its terrestrial scan) and write
// design.ifc, scan.ply and truth.json into a folder.
//
//   asbuilt-synth mep-ceiling --out DIR [--seed N] [--points N] [--components N] [--stations N]
#pragma once

namespace asbuilt::tools {

// Parses argv (argv[0] is "mep-ceiling") and runs; the process exit code:
// 0 done, 2 bad option, 1 other failures.
int MepCeilingMain(int argc, char** argv);

}  // namespace asbuilt::tools
