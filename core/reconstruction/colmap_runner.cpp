#include "core/reconstruction/colmap_runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>

#include "core/reconstruction/colmap_model.h"
#include "core/reconstruction/subprocess.h"

namespace asbuilt::reconstruction {
namespace {

std::string Flag(std::string_view name, const auto& value) { return fmt::format("--{}={}", name, value); }

std::string_view CommandOf(const std::vector<std::string>& args) {
  return args.empty() ? std::string_view("colmap") : std::string_view(args[0]);
}

}  // namespace

ColmapRunner::ColmapRunner(ColmapSettings settings, std::filesystem::path workspace, size_t images)
    : settings_(std::move(settings)), workspace_(std::move(workspace)), images_(images) {}

Status ColmapRunner::Run(ColmapStage stage, const std::vector<std::string>& args, const Progress& progress) const {
  const std::string stage_name(ColmapStageName(stage));
  std::error_code ec;
  std::filesystem::create_directories(workspace_ / "logs", ec);
  SubprocessOptions options;
  options.argv.push_back(settings_.executable);
  options.argv.insert(options.argv.end(), args.begin(), args.end());
  options.working_directory = workspace_;
  options.log_file = workspace_ / "logs" / (std::string(CommandOf(args)) + ".log");
  options.tail_bytes = 16384;
  auto fraction = std::make_shared<std::atomic<double>>(0.0);
  options.on_line = [stage, fraction, this](std::string_view line) {
    if (auto f = ColmapProgressFromLine(stage, line, images_)) fraction->store(std::max(fraction->load(), *f));
  };
  options.keep_running = [&progress, &stage_name, fraction] { return progress.Update(stage_name, fraction->load()); };
  auto result = RunSubprocess(options);
  if (!result.ok()) {
    if (result.error().code == ErrorCode::kNotFound) {
      return MakeError(ErrorCode::kFailedPrecondition,
                       fmt::format("COLMAP is not installed ({} not found on PATH)", settings_.executable));
    }
    return result.error();
  }
  if (result->cancelled) return MakeError(ErrorCode::kCancelled, "cancelled during " + stage_name);
  if (!result->succeeded()) {
    const std::string how = result->signal != 0 ? fmt::format("signal {}", result->signal)
                                                : fmt::format("exit code {}", result->exit_code);
    return MakeError(ErrorCode::kFailedPrecondition, fmt::format("COLMAP {} failed ({}): {}", CommandOf(args), how,
                                                                 ColmapFailureReason(result->tail)));
  }
  progress.Update(stage_name, 1.0);
  return Status::Ok();
}

Status ColmapRunner::ExtractFeatures(const Progress& progress) const {
  return Run(ColmapStage::kExtraction,
             {"feature_extractor", Flag("database_path", database().string()), Flag("image_path", image_dir().string()),
              Flag("ImageReader.camera_model", settings_.camera_model), "--ImageReader.single_camera_per_folder=1",
              "--SiftExtraction.use_gpu=0", Flag("SiftExtraction.num_threads", settings_.threads),
              Flag("SiftExtraction.max_image_size", settings_.max_image_size),
              Flag("SiftExtraction.max_num_features", settings_.max_features)},
             progress);
}

std::vector<std::string> ColmapRunner::MatcherArgs() const {
  switch (settings_.matcher) {
    case MatcherKind::kSpatial: {
      // The positions feature_extractor took from the EXIF GPS; is_gps
      // makes COLMAP measure distances in metres (ECEF), with height.
      const double distance = settings_.spatial_max_distance_m > 0.0 ? settings_.spatial_max_distance_m : 1e7;
      return {"spatial_matcher", "--SpatialMatching.is_gps=1", "--SpatialMatching.ignore_z=0",
              Flag("SpatialMatching.max_num_neighbors", settings_.spatial_max_neighbors),
              Flag("SpatialMatching.max_distance", distance)};
    }
    case MatcherKind::kSequential:
      return {"sequential_matcher", Flag("SequentialMatching.overlap", settings_.sequential_overlap)};
    case MatcherKind::kExhaustive:
      break;
  }
  return {"exhaustive_matcher"};
}

Status ColmapRunner::Match(const Progress& progress) const {
  std::vector<std::string> args = MatcherArgs();
  args.push_back(Flag("database_path", database().string()));
  args.push_back("--SiftMatching.use_gpu=0");
  args.push_back(Flag("SiftMatching.num_threads", settings_.threads));
  return Run(ColmapStage::kMatching, args, progress);
}

Result<std::filesystem::path> ColmapRunner::Map(const Progress& progress) const {
  const std::filesystem::path sparse = workspace_ / "sparse";
  std::error_code ec;
  std::filesystem::create_directories(sparse, ec);
  if (ec) return MakeError(ErrorCode::kIoError, fmt::format("{}: {}", sparse.string(), ec.message()));
  auto status = Run(ColmapStage::kMapping,
                    {"mapper", Flag("random_seed", settings_.random_seed), Flag("database_path", database().string()),
                     Flag("image_path", image_dir().string()), Flag("output_path", sparse.string()),
                     Flag("Mapper.num_threads", settings_.threads)},
                    progress);
  // COLMAP's mapper exits 1 when no pair of images can start a model: the
  // set does not overlap (or the photos are unrelated).
  // (With no match at all it only says "failed to create sparse model".)
  const auto said = [&status](std::string_view what) { return status.error().message.find(what) != std::string::npos; };
  if (!status.ok() && status.error().code == ErrorCode::kFailedPrecondition &&
      (said("No good initial image pair") || said("failed to create sparse model"))) {
    return MakeError(ErrorCode::kDegenerate,
                     "no two images overlap enough to start a reconstruction (unrelated photos, too little texture "
                     "or overlap); " + status.error().message);
  }
  if (!status.ok()) return status.error();
  std::filesystem::path best;
  size_t best_images = 0;
  for (const auto& entry : std::filesystem::directory_iterator(sparse, ec)) {
    if (!entry.is_directory()) continue;
    auto model = ReadColmapModel(entry.path());
    if (!model.ok()) return model.error();
    if (model->images.size() > best_images) best_images = model->images.size(), best = entry.path();
  }
  if (best.empty()) {
    return MakeError(ErrorCode::kDegenerate,
                     "COLMAP mapper registered no image pair: the images do not overlap enough (unrelated images, "
                     "too little texture, or too few features)");
  }
  return best;
}

Status ColmapRunner::Align(const std::filesystem::path& model, const std::filesystem::path& reference,
                           double max_error_m, const std::filesystem::path& output, const Progress& progress) const {
  std::error_code ec;
  std::filesystem::create_directories(output, ec);
  if (ec) return MakeError(ErrorCode::kIoError, fmt::format("{}: {}", output.string(), ec.message()));
  auto status = Run(ColmapStage::kAlignment,
                    {"model_aligner", Flag("input_path", model.string()), Flag("output_path", output.string()),
                     Flag("ref_images_path", reference.string()), "--ref_is_gps=0", "--alignment_type=custom",
                     "--estimate_scale=1", "--robust_alignment=1", Flag("robust_alignment_max_error", max_error_m),
                     "--min_common_images=3"},
                    progress);
  // model_aligner 3.8 exits 1 with "Alignment failed" when RANSAC found no
  // similarity within the threshold.
  const bool refused = !status.ok() && status.error().code == ErrorCode::kFailedPrecondition &&
                       status.error().message.find("Alignment failed") != std::string::npos;
  if (!status.ok() && !refused) return status;
  if (refused || !std::filesystem::exists(output / "images.bin", ec)) {
    return MakeError(ErrorCode::kDegenerate,
                     fmt::format("GPS alignment failed: no similarity puts 3 or more camera centres within {:.3g} m "
                                 "of their GPS positions",
                                 max_error_m));
  }
  return Status::Ok();
}

bool ColmapHasCuda(const std::string& executable) {
  SubprocessOptions options;
  options.argv = {executable, "help"};
  options.tail_bytes = 4096;
  auto result = RunSubprocess(options);
  if (!result.ok()) return false;
  return result->tail.find("with CUDA") != std::string::npos && result->tail.find("without CUDA") == std::string::npos;
}

}  // namespace asbuilt::reconstruction
