#include "server/handlers/reconstruct_handler.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include "asbuilt/v1/jobs.pb.h"
#include "core/reconstruction/reconstruction_pipeline.h"
#include "server/handlers/job_inputs.h"
#include "server/handlers/reconstruct_options.h"
#include "server/handlers/reconstruct_outputs.h"
#include "server/handlers/reconstruct_workspace.h"

namespace asbuilt::handlers {
namespace {

using Clock = std::chrono::steady_clock;

void Note(jobs::JobContext& context, storage::MessageLevel level, const std::string& text) {
  if (Status s = context.AddMessage(level, text); !s.ok()) {
    spdlog::warn("job {}: message not recorded: {}", context.job().id, s.error().ToString());
  }
}

Result<ResolvedInput> ImageSetInput(jobs::JobContext& context, const v1::SubmitJobRequest& request) {
  if (request.inputs_size() != 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("inputs: a reconstruct job takes exactly one image set, got {} inputs",
                                 request.inputs_size()));
  }
  auto input = ResolveJobInput(context.store(), context.blobs(), request.inputs(0), "inputs[0]");
  if (!input.ok()) return input.error();
  if (input->kind != storage::DatasetKind::kImageSet) {
    const std::string kind = input->kind ? std::string(storage::DatasetKindName(*input->kind)) : "of unknown kind";
    return MakeError(ErrorCode::kFailedPrecondition,
                     "inputs[0]: reconstruct needs an image set; " + DescribeInput(*input) + " is " + kind);
  }
  return input;
}

// Photos without any EXIF carry no camera, focal length or GPS: COLMAP
// would guess the focal length and the scale would be unknown. That is
// refused unless the client said GPS does not matter.
Status CheckExif(const reconstruction::GeotagSet& tags, const v1::ReconstructParams& params) {
  size_t with_exif = 0;
  for (const auto& tag : tags.images) with_exif += tag.exif.has_exif ? 1 : 0;
  if (with_exif > 0 || params.gps().ignore_gps()) return Status::Ok();
  return MakeError(ErrorCode::kFailedPrecondition,
                   fmt::format("none of the {} photos has EXIF (no camera, focal length or GPS), e.g. {}: the "
                               "reconstruction would have no scale; set params.reconstruct.gps.ignore_gps to "
                               "reconstruct in arbitrary units",
                               tags.images.size(), tags.images.front().name));
}

void NoteResult(jobs::JobContext& context, const reconstruction::ReconstructionResult& r) {
  using storage::MessageLevel;
  for (const auto& note : r.sparse.notes) Note(context, MessageLevel::kWarning, note);
  if (!r.geotags.without_gps.empty() && r.sparse.georeferenced) {
    Note(context, MessageLevel::kWarning, fmt::format("{} photos without GPS (first: {})", r.geotags.without_gps.size(),
                                                      r.geotags.without_gps.front()));
  }
  Note(context, MessageLevel::kInfo,
       fmt::format("registered {}/{} photos, {} sparse points, mean reprojection error {:.2f} px",
                   r.sparse.registered(), r.geotags.images.size(), r.sparse.model.points.size(),
                   r.sparse.model.MeanReprojectionError()));
  if (r.sparse.georeferenced) {
    Note(context, MessageLevel::kInfo,
         fmt::format("GPS alignment: scale factor {:.6f}, residual RMS {:.3f} m ({:.3f} m after the GPS prior "
                     "adjustment), ENU origin {}",
                     r.sparse.scale_factor, r.sparse.alignment_rms_m, r.sparse.final_rms_m, r.crs));
  }
  if (r.dense) {
    Note(context, MessageLevel::kInfo, fmt::format("dense ({}): {} points from {} views", r.dense->backend,
                                                   r.dense_cloud.size(), r.dense->views));
  }
}

}  // namespace

Status ReconstructHandler::Run(jobs::JobContext& context) {
  const auto start = Clock::now();
  auto request = ParseJobRequest(context.job());
  if (!request.ok()) return request.error();
  const v1::ReconstructParams& params = request->params().reconstruct();
  auto input = ImageSetInput(context, *request);
  if (!input.ok()) return input.error();
  const Progress& progress = context.progress();
  ReconstructWorkspace workspace(context.blobs(), context.job().id);
  auto photos = workspace.ExtractPhotos(input->path, DescribeInput(*input), progress.Sub(0.0, 0.03));
  if (!photos.ok()) return photos.error();
  for (const auto& skipped : photos->skipped) Note(context, storage::MessageLevel::kWarning, "skipped " + skipped);

  const reconstruction::ReconstructionOptions options = ReconstructOptionsFrom(params, context.threads());
  auto tags = reconstruction::ReadGeotags(photos->jpegs, options.geotags);
  if (!tags.ok()) return MakeError(tags.error().code, workspace.Scrub(tags.error().message));
  if (auto st = CheckExif(*tags, params); !st.ok()) return st;

  auto result = reconstruction::ReconstructImages(photos->jpegs, workspace.colmap(), options, progress.Sub(0.03, 0.97));
  if (!result.ok()) return MakeError(result.error().code, workspace.Scrub(result.error().message));
  NoteResult(context, *result);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return WriteReconstructOutputs(context, *input, *result, photos->skipped, seconds, progress.Sub(0.97, 1.0));
}

}  // namespace asbuilt::handlers
