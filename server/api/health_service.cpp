#include "server/api/health_service.h"

#include <utility>

namespace asbuilt::api {
namespace {

void SetTimestamp(std::chrono::system_clock::time_point time, google::protobuf::Timestamp* out) {
  const auto since_epoch = std::chrono::duration_cast<std::chrono::nanoseconds>(time.time_since_epoch());
  const auto seconds = std::chrono::floor<std::chrono::seconds>(since_epoch);
  out->set_seconds(seconds.count());
  out->set_nanos(static_cast<int32_t>((since_epoch - seconds).count()));
}

void SetDuration(std::chrono::nanoseconds duration, google::protobuf::Duration* out) {
  if (duration.count() < 0) duration = {};  // a steady clock never goes back; a fake one might
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(duration);
  out->set_seconds(seconds.count());
  out->set_nanos(static_cast<int32_t>((duration - seconds).count()));
}

}  // namespace

HealthService::HealthService(std::string version, QueueCountsFn queue_counts, HealthClocks clocks)
    : version_(std::move(version)),
      queue_counts_(std::move(queue_counts)),
      clocks_(std::move(clocks)),
      start_wall_(clocks_.wall()),
      start_steady_(clocks_.steady()) {}

grpc::Status HealthService::Check(grpc::ServerContext* /*context*/,
                                  const v1::HealthCheckRequest* /*request*/,
                                  v1::HealthCheckResponse* response) {
  response->set_status(serving_.load() ? v1::SERVING_STATUS_SERVING : v1::SERVING_STATUS_NOT_SERVING);
  response->set_version(version_);
  SetTimestamp(start_wall_, response->mutable_start_time());
  SetDuration(clocks_.steady() - start_steady_, response->mutable_uptime());
  const QueueCounts counts = queue_counts_ ? queue_counts_() : QueueCounts{};
  response->set_queued_jobs(counts.queued);
  response->set_running_jobs(counts.running);
  return grpc::Status::OK;
}

}  // namespace asbuilt::api
