#include "core/reconstruction/sparse_reconstruction.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <tuple>

#include "core/reconstruction/similarity_transform.h"

namespace asbuilt::reconstruction {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// Images share intrinsics when they come from the same physical camera:
// the same make, model, focal length and frame size. Each such camera is
// one folder, so COLMAP's single_camera_per_folder makes one camera of it.
std::vector<std::string> CameraFolders(const GeotagSet& geotags) {
  std::map<std::tuple<std::string, std::string, long, uint32_t, uint32_t>, std::string> folders;
  std::vector<std::string> out;
  for (const ImageGeotag& tag : geotags.images) {
    const long focal_um = tag.exif.focal_length_mm ? std::lround(*tag.exif.focal_length_mm * 1000.0) : -1;
    const auto key = std::make_tuple(tag.exif.make, tag.exif.model, focal_um, tag.exif.width, tag.exif.height);
    auto it = folders.find(key);
    if (it == folders.end()) it = folders.emplace(key, fmt::format("camera{}", folders.size())).first;
    out.push_back(it->second);
  }
  return out;
}

Status LinkImages(const GeotagSet& geotags, const std::filesystem::path& image_dir, std::vector<ImageResult>& images) {
  const std::vector<std::string> folders = CameraFolders(geotags);
  for (size_t i = 0; i < geotags.images.size(); ++i) {
    const ImageGeotag& tag = geotags.images[i];
    const std::filesystem::path dir = image_dir / folders[i];
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const std::filesystem::path target = std::filesystem::absolute(tag.file, ec);
    if (!ec) std::filesystem::create_symlink(target, dir / tag.name, ec);
    if (ec) return MakeError(ErrorCode::kIoError, fmt::format("{}: cannot link {}: {}", dir.string(), tag.name, ec.message()));
    ImageResult r;
    r.name = tag.name;
    r.colmap_name = folders[i] + "/" + tag.name;
    r.has_gps = tag.has_position();
    if (r.has_gps) r.gps_enu = tag.enu;
    images.push_back(r);
  }
  return Status::Ok();
}

MatcherKind ChooseMatcher(const GeotagSet& geotags, const SparseOptions& options) {
  if (!options.auto_matcher) return options.colmap.matcher;
  if (geotags.images.size() <= options.exhaustive_max_images || geotags.with_gps() < geotags.images.size()) {
    return MatcherKind::kExhaustive;
  }
  return MatcherKind::kSpatial;
}

double MedianHorizontalSigma(const GeotagSet& geotags) {
  std::vector<double> s;
  for (const ImageGeotag& tag : geotags.images) {
    if (tag.has_position()) s.push_back(tag.horizontal_sigma_m);
  }
  if (s.empty()) return 0.0;
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  return s[s.size() / 2];
}

// Residuals of every registered, geotagged image; returns their RMS.
double Residuals(const ColmapModel& model, std::vector<ImageResult>& images, double ImageResult::*field) {
  double sum = 0.0;
  size_t n = 0;
  for (ImageResult& r : images) {
    if (!r.registered || !r.has_gps) continue;
    const double d = (model.images.at(r.image_id).Center() - r.gps_enu).norm();
    r.*field = d;
    sum += d * d;
    ++n;
  }
  return n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n));
}

void MarkRegistered(const ColmapModel& model, std::vector<ImageResult>& images) {
  std::map<std::string, uint32_t> ids;
  for (const auto& [id, image] : model.images) ids[image.name] = id;
  for (ImageResult& r : images) {
    auto it = ids.find(r.colmap_name);
    r.registered = it != ids.end();
    if (r.registered) r.image_id = it->second;
  }
}

Status WriteReference(const std::vector<ImageResult>& images, const std::filesystem::path& file) {
  std::ofstream out(file);
  for (const ImageResult& r : images) {
    if (r.registered && r.has_gps) out << fmt::format("{} {:.6f} {:.6f} {:.6f}\n", r.colmap_name, r.gps_enu.x(), r.gps_enu.y(), r.gps_enu.z());
  }
  out.close();
  if (!out) return MakeError(ErrorCode::kIoError, fmt::format("{}: cannot write the GPS reference", file.string()));
  return Status::Ok();
}

// The similarity model_aligner applied, recovered from the camera centres
// before and after (COLMAP 3.8 prints only its residuals).
Result<double> ScaleBetween(const ColmapModel& before, const ColmapModel& after) {
  std::vector<Eigen::Vector3d> from, to;
  for (const auto& [id, image] : before.images) {
    auto it = after.images.find(id);
    if (it == after.images.end()) continue;
    from.push_back(image.Center());
    to.push_back(it->second.Center());
  }
  auto s = EstimateSimilarity(from, to);
  if (!s.ok()) return s.error();
  return s->scale;
}

class SparseRun {
 public:
  SparseRun(const GeotagSet& geotags, const std::filesystem::path& workspace, const SparseOptions& options,
            const Progress& progress)
      : geotags_(geotags), workspace_(workspace), options_(options), progress_(progress) {}

  Result<SparseResult> Run() {
    if (geotags_.images.size() < 2) {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("{} image(s): a reconstruction needs at least 2 overlapping photos",
                                   geotags_.images.size()));
    }
    result_.matcher = ChooseMatcher(geotags_, options_);
    if (result_.matcher == MatcherKind::kSpatial && geotags_.with_gps() < geotags_.images.size()) {
      return MakeError(ErrorCode::kFailedPrecondition,
                       fmt::format("spatial matching needs GPS on every image; {} have none (first: {})",
                                   geotags_.without_gps.size(), geotags_.without_gps.front()));
    }
    ColmapSettings settings = options_.colmap;
    settings.matcher = result_.matcher;
    ColmapRunner colmap(settings, workspace_, geotags_.images.size());
    if (auto st = LinkImages(geotags_, colmap.image_dir(), result_.images); !st.ok()) return st.error();
    if (auto st = Timed("feature extraction", [&] { return colmap.ExtractFeatures(progress_.Sub(0.0, 0.15)); }); !st.ok()) {
      return st.error();
    }
    if (auto st = Timed("matching", [&] { return colmap.Match(progress_.Sub(0.15, 0.45)); }); !st.ok()) return st.error();
    std::filesystem::path model_dir;
    auto st = Timed("mapping", [&]() -> Status {
      auto mapped = colmap.Map(progress_.Sub(0.45, 0.8));
      if (!mapped.ok()) return mapped.error();
      model_dir = *mapped;
      return Status::Ok();
    });
    if (!st.ok()) return st.error();
    auto model = ReadColmapModel(model_dir);
    if (!model.ok()) return model.error();
    result_.model = std::move(*model);
    MarkRegistered(result_.model, result_.images);
    NoteUnregistered();
    if (auto georef = Georeference(colmap, model_dir); !georef.ok()) return georef.error();
    return std::move(result_);
  }

 private:
  template <typename F>
  Status Timed(const std::string& stage, F&& f) {
    const auto start = Clock::now();
    Status st = f();
    result_.times.push_back({stage, Seconds(start)});
    return st;
  }

  void NoteUnregistered() {
    std::vector<std::string> missing;
    for (const ImageResult& r : result_.images) {
      if (!r.registered) missing.push_back(r.name);
    }
    if (missing.empty()) return;
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 10; ++i) list += (i ? ", " : "") + missing[i];
    result_.notes.push_back(fmt::format("{} of {} images not registered: {}{}", missing.size(), result_.images.size(),
                                        list, missing.size() > 10 ? ", ..." : ""));
  }

  size_t RegisteredWithGps() const {
    return static_cast<size_t>(std::count_if(result_.images.begin(), result_.images.end(),
                                             [](const ImageResult& r) { return r.registered && r.has_gps; }));
  }

  Status Georeference(const ColmapRunner& colmap, const std::filesystem::path& model_dir) {
    if (!geotags_.frame || RegisteredWithGps() < 3) {
      result_.notes.push_back(fmt::format(
          "scale unknown: {} registered image(s) with GPS, 3 are needed to align the model to the earth; the cloud is "
          "in COLMAP's arbitrary units",
          RegisteredWithGps()));
      return Status::Ok();
    }
    const double sigma = MedianHorizontalSigma(geotags_);
    result_.alignment_max_error_m = options_.alignment_max_error_m > 0.0 ? options_.alignment_max_error_m : 3.0 * sigma;
    const std::filesystem::path reference = workspace_ / "gps_enu.txt";
    const std::filesystem::path aligned_dir = workspace_ / "aligned";
    if (auto st = WriteReference(result_.images, reference); !st.ok()) return st;
    auto st = Timed("alignment", [&] {
      return colmap.Align(model_dir, reference, result_.alignment_max_error_m, aligned_dir, progress_.Sub(0.8, 0.85));
    });
    if (!st.ok()) return st;
    auto aligned = ReadColmapModel(aligned_dir);
    if (!aligned.ok()) return aligned.error();
    auto scale = ScaleBetween(result_.model, *aligned);
    if (!scale.ok()) return scale.error();
    result_.scale_factor = *scale;
    result_.model = std::move(*aligned);
    result_.georeferenced = true;
    result_.alignment_rms_m = Residuals(result_.model, result_.images, &ImageResult::aligned_residual_m);
    for (ImageResult& r : result_.images) {
      if (r.registered) r.aligned_centre = result_.model.images.at(r.image_id).Center();
      if (r.registered && r.has_gps && r.aligned_residual_m <= result_.alignment_max_error_m) ++result_.alignment_inliers;
    }
    if (options_.position_priors) {
      if (auto adjusted = AdjustWithPriors(); !adjusted.ok()) return adjusted;
    }
    result_.final_rms_m = Residuals(result_.model, result_.images, &ImageResult::final_residual_m);
    return Status::Ok();
  }

  Status AdjustWithPriors() {
    std::map<uint32_t, PositionPrior> priors;
    for (size_t i = 0; i < result_.images.size(); ++i) {
      const ImageResult& r = result_.images[i];
      if (!r.registered || !r.has_gps) continue;
      priors[r.image_id] = PositionPrior{r.gps_enu, geotags_.images[i].horizontal_sigma_m,
                                         geotags_.images[i].vertical_sigma_m};
    }
    const auto start = Clock::now();
    auto summary = AdjustWithPositionPriors(result_.model, priors, options_.prior_adjustment, progress_.Sub(0.85, 1.0));
    result_.times.push_back({"pose prior adjustment", Seconds(start)});
    if (!summary.ok()) return summary.error();
    result_.priors = *summary;
    return Status::Ok();
  }

  const GeotagSet& geotags_;
  std::filesystem::path workspace_;
  const SparseOptions& options_;
  const Progress& progress_;
  SparseResult result_;
};

}  // namespace

size_t SparseResult::registered() const {
  return static_cast<size_t>(std::count_if(images.begin(), images.end(), [](const ImageResult& r) { return r.registered; }));
}

Result<SparseResult> ReconstructSparse(const GeotagSet& geotags, const std::filesystem::path& workspace,
                                       const SparseOptions& options, const Progress& progress) {
  return SparseRun(geotags, workspace, options, progress).Run();
}

}  // namespace asbuilt::reconstruction
