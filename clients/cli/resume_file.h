// What an interrupted upload needs to continue: a small JSON file per file
// content, $XDG_CACHE_HOME/asbuilt/uploads/<sha256>.json (or
// ~/.cache/asbuilt/uploads), holding the server's upload id. Re-running the
// same `asbuilt upload` finds it by the file's SHA-256 and resumes from the
// server's acknowledged offset instead of sending the file again.
#pragma once

#include <grpcpp/support/status.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace asbuilt::cli {

struct ResumeRecord {
  std::string sha256;     // of the whole file; also the record's file name
  std::string upload_id;  // the server's id of the incomplete upload
  std::string server;     // the --server it was started on (another server knows nothing of it)
  uint64_t size = 0;      // bytes of the file
  std::string kind;       // "point_cloud", ...
  std::string name;       // the dataset's display name
  std::string path;       // the local file, for people reading the folder
};

// $XDG_CACHE_HOME/asbuilt/uploads, else $HOME/.cache/asbuilt/uploads; empty
// when neither variable is set (resuming is then off).
std::filesystem::path DefaultResumeDirectory();

class ResumeStore {
 public:
  // An empty directory disables the store (Load finds nothing, Save does nothing).
  explicit ResumeStore(std::filesystem::path directory) : directory_(std::move(directory)) {}

  bool enabled() const { return !directory_.empty(); }
  // The record for this content, if one is stored and readable. A corrupt
  // record is treated as absent (it only costs a fresh upload).
  std::optional<ResumeRecord> Load(const std::string& sha256) const;
  // Creates the directory when missing; the file is replaced atomically.
  grpc::Status Save(const ResumeRecord& record) const;
  void Remove(const std::string& sha256) const;
  std::filesystem::path PathFor(const std::string& sha256) const;

 private:
  std::filesystem::path directory_;
};

// The JSON text of a record and back (nullopt for anything malformed).
std::string ResumeRecordToJson(const ResumeRecord& record);
std::optional<ResumeRecord> ResumeRecordFromJson(const std::string& json);

}  // namespace asbuilt::cli
