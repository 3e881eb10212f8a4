// The subcommands of asbuilt-cloud, apart from argument parsing (which
// stays in the main file so CLI11 is compiled once).
#pragma once

#include <string>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/io/base/read_options.h"

namespace asbuilt::tools {

struct InfoArgs {
  std::string input;
  bool json = false;
  bool skip_scale = false;
  bool drop_non_finite = false;
  io::ReadOptions read;
};

struct ConvertArgs {
  std::string input, output, write_columns;
  bool ascii = false, compressed = false, big_endian = false, force_double = false;
  bool drop_non_finite = false;
  io::ReadOptions read;
};

struct PreprocessArgs {
  std::string input, output;
  bool dedup = false;
  double dedup_tolerance = 0.0;
  double voxel = 0.0;
  bool sor = false;
  int sor_k = 20;
  double sor_std = 2.0;
  bool normals = false;
  int normals_k = 0;
  double normals_radius = 0.0;
  bool sort = false;
  int threads = 0;
  bool drop_non_finite = false;
  io::ReadOptions read;
};

// Progress as one rewritten line on stderr.
Progress StderrProgress();

Status RunInfo(InfoArgs args);
Status RunConvert(ConvertArgs args);
Status RunPreprocess(PreprocessArgs args, const Progress& progress);

}  // namespace asbuilt::tools
