#include "clients/cli/resume_file.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <system_error>

#include "clients/cli/local_files.h"
#include "server/storage/sha256.h"

namespace asbuilt::cli {
namespace {

constexpr const char* kSchema = "asbuilt.cli.upload_resume.v1";

}  // namespace

std::filesystem::path DefaultResumeDirectory() {
  if (const char* cache = std::getenv("XDG_CACHE_HOME"); cache && *cache) {
    return std::filesystem::path(cache) / "asbuilt" / "uploads";
  }
  if (const char* home = std::getenv("HOME"); home && *home) {
    return std::filesystem::path(home) / ".cache" / "asbuilt" / "uploads";
  }
  return {};
}

std::string ResumeRecordToJson(const ResumeRecord& record) {
  nlohmann::json json = {{"schema", kSchema},          {"sha256", record.sha256}, {"upload_id", record.upload_id},
                         {"server", record.server},    {"size", record.size},     {"kind", record.kind},
                         {"name", record.name},        {"path", record.path}};
  std::string text = json.dump(2);
  text += '\n';
  return text;
}

std::optional<ResumeRecord> ResumeRecordFromJson(const std::string& text) {
  nlohmann::json json = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!json.is_object() || json.value("schema", "") != kSchema) return std::nullopt;
  ResumeRecord record;
  try {
    record.sha256 = json.at("sha256").get<std::string>();
    record.upload_id = json.at("upload_id").get<std::string>();
    record.server = json.at("server").get<std::string>();
    record.size = json.at("size").get<uint64_t>();
    record.kind = json.value("kind", "");
    record.name = json.value("name", "");
    record.path = json.value("path", "");
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
  if (!storage::IsSha256Hex(record.sha256) || record.upload_id.empty()) return std::nullopt;
  return record;
}

std::filesystem::path ResumeStore::PathFor(const std::string& sha256) const { return directory_ / fmt::format("{}.json", sha256); }

std::optional<ResumeRecord> ResumeStore::Load(const std::string& sha256) const {
  // The digest names the file, so only a well-formed digest reaches the path.
  if (!enabled() || !storage::IsSha256Hex(sha256)) return std::nullopt;
  std::string text;
  if (!ReadTextFile(PathFor(sha256), &text).ok()) return std::nullopt;
  std::optional<ResumeRecord> record = ResumeRecordFromJson(text);
  if (!record) {
    spdlog::warn("ignoring the unreadable resume file {}", PathFor(sha256).string());
    return std::nullopt;
  }
  if (record->sha256 != sha256) return std::nullopt;
  return record;
}

grpc::Status ResumeStore::Save(const ResumeRecord& record) const {
  if (!enabled()) return grpc::Status::OK;
  if (!storage::IsSha256Hex(record.sha256)) {
    return grpc::Status(grpc::StatusCode::INTERNAL, "resume record without a valid sha256");
  }
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec) {
    return grpc::Status(grpc::StatusCode::UNKNOWN, fmt::format("{}: cannot create: {}", directory_.string(), ec.message()));
  }
  return WriteFileAtomically(PathFor(record.sha256), ResumeRecordToJson(record));
}

void ResumeStore::Remove(const std::string& sha256) const {
  if (!enabled() || !storage::IsSha256Hex(sha256)) return;
  std::error_code ec;
  std::filesystem::remove(PathFor(sha256), ec);
}

}  // namespace asbuilt::cli
