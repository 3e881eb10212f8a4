#include "server/views/view_service.h"

#include <set>

#include "server/api/status_mapping.h"
#include "server/storage/safe_names.h"

namespace asbuilt::views {
namespace {

constexpr int kMaxTilesPerCall = 256;
constexpr uint32_t kMaxPointsPerPart = 65536;

void SetVec(const Eigen::Vector3d& v, v1::Vec3d* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

void SetBounds(const Bounds3d& b, v1::Bounds* out) {
  SetVec(b.min, out->mutable_min());
  SetVec(b.max, out->mutable_max());
}

void FillIndex(const ViewLodHeader& h, v1::ViewIndex* out) {
  SetVec(h.origin, out->mutable_origin());
  SetBounds(h.bounds, out->mutable_bounds());
  out->set_point_count(h.point_count);
  out->set_root_cell_size(h.root_cell_size);
  out->set_level_count(h.level_count);
  if (h.channels.rgb) out->add_channels("rgb");
  if (h.channels.intensity) out->add_channels("intensity");
  if (h.channels.label) out->add_channels("label");
  if (h.channels.object_id) out->add_channels("object_id");
  SetVec(h.cube_min, out->mutable_cube_min());
  out->set_cube_size(h.cube_size);
  for (const ViewTileRange& t : h.tiles) {
    v1::ViewTileInfo* tile = out->add_tiles();
    tile->set_level(t.level);
    tile->set_x(t.x);
    tile->set_y(t.y);
    tile->set_z(t.z);
    tile->set_point_count(t.count);
    tile->set_parent(t.parent);
  }
}

Status CheckTileList(const v1::GetViewTilesRequest& request, size_t tile_count) {
  if (request.tiles_size() == 0 || request.tiles_size() > kMaxTilesPerCall) {
    return MakeError(ErrorCode::kInvalidArgument, "tiles: must name 1.." + std::to_string(kMaxTilesPerCall) +
                                                      " tiles, got " + std::to_string(request.tiles_size()));
  }
  std::set<uint32_t> seen;
  for (int i = 0; i < request.tiles_size(); ++i) {
    const uint32_t tile = request.tiles(i);
    const std::string field = "tiles[" + std::to_string(i) + "]";
    if (tile >= tile_count) {
      return MakeError(ErrorCode::kInvalidArgument, field + ": tile " + std::to_string(tile) + " of a view with " +
                                                        std::to_string(tile_count) + " tiles");
    }
    if (!seen.insert(tile).second) {
      return MakeError(ErrorCode::kInvalidArgument, field + ": tile " + std::to_string(tile) + " is named twice");
    }
  }
  return Status::Ok();
}

void FillPart(ViewTilePart&& part, v1::ViewTile* out) {
  out->set_tile(part.tile);
  out->set_first_point(part.first);
  out->set_point_count(part.count);
  out->set_positions(std::move(part.positions));
  out->set_rgb(std::move(part.rgb));
  out->set_intensity(std::move(part.intensity));
  out->set_labels(std::move(part.labels));
  out->set_object_ids(std::move(part.object_ids));
}

}  // namespace

Result<std::shared_ptr<const CachedView>> ViewServiceImpl::ViewOf(const grpc::ServerContext& context,
                                                                  const std::string& dataset_id, bool* built_now) {
  auto caller = auth_.Authenticate(context);
  if (!caller.ok()) return caller.error();
  if (auto st = storage::ValidateId(dataset_id, storage::IdKind::kDataset, "dataset_id"); !st.ok()) return st.error();
  auto dataset = store_.GetDataset(dataset_id);
  if (!dataset.ok()) return dataset.error();
  if (dataset->owner != caller->owner) return MakeError(ErrorCode::kNotFound, "dataset " + dataset_id + " not found");
  const std::string what = "dataset " + dataset_id + " (" + dataset->name + ")";
  if (dataset->kind != storage::DatasetKind::kPointCloud || dataset->files.size() != 1) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     what + " is a " + std::string(storage::DatasetKindName(dataset->kind)) + ", not a point cloud");
  }
  return cache_.Get(dataset->files.front(), what, built_now);
}

grpc::Status ViewServiceImpl::GetViewIndex(grpc::ServerContext* context, const v1::GetViewIndexRequest* request,
                                           v1::ViewIndex* response) {
  bool built_now = false;
  auto view = ViewOf(*context, request->dataset_id(), &built_now);
  if (!view.ok()) return api::ToGrpcStatus(view.error());
  response->set_dataset_id(request->dataset_id());
  FillIndex((*view)->header, response);
  response->set_built_now(built_now);
  return grpc::Status::OK;
}

grpc::Status ViewServiceImpl::GetViewTiles(grpc::ServerContext* context, const v1::GetViewTilesRequest* request,
                                           grpc::ServerWriter<v1::ViewTile>* writer) {
  bool built_now = false;
  auto view = ViewOf(*context, request->dataset_id(), &built_now);
  if (!view.ok()) return api::ToGrpcStatus(view.error());
  const ViewLodHeader& header = (*view)->header;
  if (auto st = CheckTileList(*request, header.tiles.size()); !st.ok()) return api::ToGrpcStatus(st.error());
  auto blob = cache_.Open(**view);
  if (!blob.ok()) return api::ToGrpcStatus(blob.error());
  const ReadAt read = BlobReadAt(*blob);
  const std::string what = "view of dataset " + request->dataset_id();
  for (uint32_t tile : request->tiles()) {
    const uint32_t total = header.tiles[tile].count;
    for (uint32_t first = 0; first < total; first += kMaxPointsPerPart) {
      if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
      auto part = ReadViewTilePart(read, header, tile, first, std::min(kMaxPointsPerPart, total - first), what);
      if (!part.ok()) return api::ToGrpcStatus(part.error());
      v1::ViewTile message;
      FillPart(std::move(*part), &message);
      if (!writer->Write(message)) return grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
    }
  }
  return grpc::Status::OK;
}

}  // namespace asbuilt::views
