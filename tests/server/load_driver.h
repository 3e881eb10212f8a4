// Many clients at once against one asbuiltd: each uploads a cloud over the
// client stream, submits a preprocess job and watches it to the end, while
// pollers time GetJob. Shared by the bounded load test (errors and memory)
// and the load benchmark (throughput and latency).
#pragma once

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <string>
#include <vector>

namespace asbuilt::testing {

struct LoadOptions {
  int clients = 50;
  int pollers = 4;                  // threads calling GetJob in a loop
  std::vector<std::string> files;   // one per client (reused round-robin): the clouds to upload
  size_t chunk_bytes = size_t{1} << 20;
};

struct LoadResult {
  int uploads_ok = 0;
  int jobs_succeeded = 0;
  std::vector<std::string> errors;  // one line per failed call
  uint64_t bytes_uploaded = 0;
  double upload_seconds = 0.0;      // first upload start to last upload end
  double total_seconds = 0.0;
  std::vector<double> get_job_seconds;  // every GetJob latency
  double Percentile(double p) const;    // of get_job_seconds, p in [0, 1]
};

LoadResult RunLoad(const std::shared_ptr<grpc::Channel>& channel, const LoadOptions& options);

// Peak resident memory (VmHWM) of a process, bytes; 0 when unknown.
uint64_t PeakRssBytes(int pid);

}  // namespace asbuilt::testing
