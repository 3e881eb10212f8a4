#include "server/storage/metadata_store.h"

#include <array>
#include <utility>

namespace asbuilt::storage {
namespace {

constexpr std::array<std::pair<DatasetKind, std::string_view>, 4> kKinds = {{
    {DatasetKind::kPointCloud, "point_cloud"},
    {DatasetKind::kImageSet, "image_set"},
    {DatasetKind::kDesignModel, "design_model"},
    {DatasetKind::kPipeCatalog, "pipe_catalog"},
}};

constexpr std::array<std::pair<JobState, std::string_view>, 5> kStates = {{
    {JobState::kQueued, "queued"},
    {JobState::kRunning, "running"},
    {JobState::kSucceeded, "succeeded"},
    {JobState::kFailed, "failed"},
    {JobState::kCancelled, "cancelled"},
}};

}  // namespace

std::string_view DatasetKindName(DatasetKind kind) {
  for (const auto& [k, name] : kKinds) {
    if (k == kind) return name;
  }
  return "unknown";
}

std::optional<DatasetKind> ParseDatasetKind(std::string_view name) {
  for (const auto& [k, n] : kKinds) {
    if (n == name) return k;
  }
  return std::nullopt;
}

std::string_view JobStateName(JobState state) {
  for (const auto& [s, name] : kStates) {
    if (s == state) return name;
  }
  return "unknown";
}

std::optional<JobState> ParseJobState(std::string_view name) {
  for (const auto& [s, n] : kStates) {
    if (n == name) return s;
  }
  return std::nullopt;
}

bool IsTerminal(JobState state) {
  return state == JobState::kSucceeded || state == JobState::kFailed || state == JobState::kCancelled;
}

bool IsLegalTransition(JobState from, JobState to) {
  switch (from) {
    case JobState::kQueued:
      return to == JobState::kRunning || to == JobState::kCancelled || to == JobState::kFailed;
    case JobState::kRunning:
      return to == JobState::kSucceeded || to == JobState::kFailed || to == JobState::kCancelled ||
             to == JobState::kQueued;
    default:
      return false;  // finished jobs stay finished
  }
}

std::string_view MessageLevelName(MessageLevel level) {
  switch (level) {
    case MessageLevel::kInfo: return "info";
    case MessageLevel::kWarning: return "warning";
    case MessageLevel::kError: return "error";
  }
  return "info";
}

}  // namespace asbuilt::storage
