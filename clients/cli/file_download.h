// Downloads a server stream of DataChunks (a dataset's or an artifact's
// bytes) into a local file that is never seen half-written: the bytes go to
// ".NAME.part" beside it, are checked against the size and SHA-256 the
// server listed, fsync'ed and renamed over NAME. A ".part" left by an
// interrupted run is continued from its length (the download's offset), and
// a dropped connection (UNAVAILABLE) is retried with backoff the same way.
#pragma once

#include <grpcpp/grpcpp.h>
#include <grpcpp/support/sync_stream.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "asbuilt/v1/common.pb.h"
#include "clients/cli/progress_bar.h"

namespace asbuilt::cli {

class ClientConnection;

// Starts the server stream of the bytes from `offset` on `context` (already
// prepared with the token).
using ChunkStreamOpener =
    std::function<std::unique_ptr<grpc::ClientReaderInterface<v1::DataChunk>>(grpc::ClientContext*, uint64_t offset)>;

struct DownloadSpec {
  std::filesystem::path destination;
  uint64_t size = 0;   // as the server listed it
  std::string sha256;  // lowercase hex, as the server listed it
  std::string label = "download";
  ProgressMode progress = ProgressMode::kAuto;
  int max_retries = -1;  // -1 = kMaxTransientRetries
};

struct DownloadOutcome {
  bool already_present = false;  // destination already held exactly these bytes
  uint64_t resumed_from = 0;     // bytes of a .part file continued
};

// DATA_LOSS when the bytes do not match the listed size or SHA-256 (the
// .part file is then removed), or chunks arrive out of order; the server's
// status otherwise.
grpc::Status DownloadToFile(ClientConnection& connection, const ChunkStreamOpener& open, const DownloadSpec& spec,
                            DownloadOutcome* outcome);

// ".NAME.part" in NAME's folder.
std::filesystem::path PartialPathFor(const std::filesystem::path& destination);

}  // namespace asbuilt::cli
