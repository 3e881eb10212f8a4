// asbuilt-cloud: inspect, convert and pre-process point-cloud files with the
// AsBuilt core, from the shell. The same readers, writers and algorithms the
// server runs, so a file that works here works there.
//
//   asbuilt-cloud info scan.las [--json]
//   asbuilt-cloud convert scan.pcd scan.ply [--ascii] [--double]
//   asbuilt-cloud preprocess scan.ply out.ply [--dedup] [--voxel 0.01] [--sor] [--normals]
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <string>

#include "core/io/cloud_io.h"
#include "tools/asbuilt_cloud/cloud_commands.h"

int main(int argc, char** argv) {
  using namespace asbuilt::tools;
  spdlog::set_default_logger(spdlog::stderr_color_mt("asbuilt-cloud"));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");

  CLI::App app{"asbuilt-cloud: inspect, convert and pre-process point clouds"};
  app.require_subcommand(1);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "no progress on stderr");

  InfoArgs info;
  auto* info_cmd = app.add_subcommand("info", "format, points, attributes, bounds, spacing and noise");
  info_cmd->add_option("file", info.input, "point-cloud file")->required();
  info_cmd->add_flag("--json", info.json, "machine-readable output");
  info_cmd->add_flag("--no-scale", info.skip_scale, "skip the spacing/noise estimate");
  info_cmd->add_option("--columns", info.read.text.columns, "text column mapping, e.g. x,y,z,intensity");
  info_cmd->add_flag("--drop-nan", info.drop_non_finite, "drop NaN/Inf points instead of failing");

  ConvertArgs convert;
  auto* convert_cmd = app.add_subcommand("convert", "rewrite a cloud in another format (by extension)");
  convert_cmd->add_option("input", convert.input)->required();
  convert_cmd->add_option("output", convert.output)->required();
  convert_cmd->add_flag("--ascii", convert.ascii, "ascii PLY/PCD");
  convert_cmd->add_flag("--compressed", convert.compressed, "binary_compressed PCD");
  convert_cmd->add_flag("--big-endian", convert.big_endian, "binary big-endian PLY");
  convert_cmd->add_flag("--double", convert.force_double, "float64 coordinates");
  convert_cmd->add_option("--columns", convert.read.text.columns, "input text column mapping");
  convert_cmd->add_option("--out-columns", convert.write_columns, "output text columns");
  convert_cmd->add_flag("--drop-nan", convert.drop_non_finite, "drop NaN/Inf points instead of failing");

  PreprocessArgs pre;
  auto* pre_cmd = app.add_subcommand("preprocess", "duplicates, voxel grid, outliers, normals, spatial sort");
  pre_cmd->add_option("input", pre.input)->required();
  pre_cmd->add_option("output", pre.output)->required();
  pre_cmd->add_flag("--dedup", pre.dedup, "remove near-coincident points");
  pre_cmd->add_option("--dedup-tolerance", pre.dedup_tolerance, "m (default: from the data)");
  pre_cmd->add_option("--voxel", pre.voxel, "voxel size in m (0 = off)");
  pre_cmd->add_flag("--sor", pre.sor, "statistical outlier removal");
  pre_cmd->add_option("--sor-k", pre.sor_k, "neighbours")->default_val(20);
  pre_cmd->add_option("--sor-std", pre.sor_std, "std ratio")->default_val(2.0);
  pre_cmd->add_flag("--normals", pre.normals, "PCA normals + curvature (auto radius)");
  pre_cmd->add_option("--normals-k", pre.normals_k, "use the k nearest instead of the auto radius");
  pre_cmd->add_option("--normals-radius", pre.normals_radius, "use this radius (m)");
  pre_cmd->add_flag("--sort", pre.sort, "Morton-sort the output (keeps original_index)");
  pre_cmd->add_option("--threads", pre.threads, "0 = all cores")->default_val(0);
  pre_cmd->add_flag("--drop-nan", pre.drop_non_finite, "drop NaN/Inf points instead of failing");

  CLI11_PARSE(app, argc, argv);
  const asbuilt::Progress progress = quiet ? asbuilt::Progress() : StderrProgress();
  info.read.progress = convert.read.progress = pre.read.progress = progress;

  asbuilt::Status status;
  if (*info_cmd) status = RunInfo(info);
  if (*convert_cmd) status = RunConvert(convert);
  if (*pre_cmd) status = RunPreprocess(pre, progress);
  if (!status.ok()) {
    spdlog::error("{}", status.error().ToString());
    return status.error().code == asbuilt::ErrorCode::kInvalidArgument ? 2 : 1;
  }
  return 0;
}
