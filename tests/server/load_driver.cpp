#include "tests/server/load_driver.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "asbuilt/v1/datasets.grpc.pb.h"
#include "asbuilt/v1/jobs.grpc.pb.h"

namespace asbuilt::testing {
namespace {

using Clock = std::chrono::steady_clock;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct Shared {
  std::mutex mutex;
  LoadResult result;
  std::vector<std::string> job_ids;
  std::atomic<bool> done{false};
  Clock::time_point first_upload_start = Clock::time_point::max();
  Clock::time_point last_upload_end = Clock::time_point::min();

  void Error(const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex);
    result.errors.push_back(what);
  }
};

std::unique_ptr<grpc::ClientContext> Context() {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::minutes(10));
  return context;
}

// One client: upload, submit, watch.
void Client(int index, v1::DatasetService::Stub& datasets, v1::JobService::Stub& jobs, const std::string& bytes,
            size_t chunk_bytes, Shared& shared) {
  const auto start = Clock::now();
  v1::UploadStatus status;
  {
    auto context = Context();
    auto writer = datasets.UploadDataset(context.get(), &status);
    v1::UploadDatasetRequest header;
    header.mutable_header()->set_name("load-" + std::to_string(index) + ".ply");
    header.mutable_header()->set_kind(v1::DATASET_KIND_POINT_CLOUD);
    header.mutable_header()->set_total_size(bytes.size());
    writer->Write(header);
    for (size_t at = 0; at < bytes.size(); at += chunk_bytes) {
      v1::UploadDatasetRequest chunk;
      chunk.mutable_chunk()->set_offset(at);
      chunk.mutable_chunk()->set_data(bytes.substr(at, chunk_bytes));
      if (!writer->Write(chunk)) break;
    }
    writer->WritesDone();
    const grpc::Status st = writer->Finish();
    if (!st.ok() || !status.complete()) {
      shared.Error("client " + std::to_string(index) + " upload: " + st.error_message());
      return;
    }
  }
  const auto uploaded = Clock::now();
  {
    std::lock_guard<std::mutex> lock(shared.mutex);
    ++shared.result.uploads_ok;
    shared.result.bytes_uploaded += bytes.size();
    shared.first_upload_start = std::min(shared.first_upload_start, start);
    shared.last_upload_end = std::max(shared.last_upload_end, uploaded);
  }
  v1::SubmitJobRequest submit;
  submit.set_type(v1::JOB_TYPE_PREPROCESS);
  submit.add_inputs()->set_dataset_id(status.dataset().id());
  submit.mutable_params()->mutable_preprocess()->set_voxel_size(0.05);
  v1::Job job;
  {
    auto context = Context();
    const grpc::Status st = jobs.SubmitJob(context.get(), submit, &job);
    if (!st.ok()) {
      shared.Error("client " + std::to_string(index) + " submit: " + st.error_message());
      return;
    }
  }
  {
    std::lock_guard<std::mutex> lock(shared.mutex);
    shared.job_ids.push_back(job.id());
  }
  auto context = Context();
  v1::WatchJobRequest watch;
  watch.set_id(job.id());
  auto reader = jobs.WatchJob(context.get(), watch);
  v1::JobEvent event;
  v1::JobState last = v1::JOB_STATE_UNSPECIFIED;
  while (reader->Read(&event)) last = event.state();
  const grpc::Status st = reader->Finish();
  if (!st.ok() || last != v1::JOB_STATE_SUCCEEDED) {
    shared.Error("client " + std::to_string(index) + " watch: " + st.error_message() + " state " +
                 v1::JobState_Name(last) + " " + event.error().reason());
    return;
  }
  std::lock_guard<std::mutex> lock(shared.mutex);
  ++shared.result.jobs_succeeded;
}

void Poller(v1::JobService::Stub& jobs, Shared& shared, unsigned seed) {
  std::mt19937 random(seed);
  std::vector<double> latencies;
  while (!shared.done.load()) {
    std::string id;
    {
      std::lock_guard<std::mutex> lock(shared.mutex);
      if (!shared.job_ids.empty()) id = shared.job_ids[random() % shared.job_ids.size()];
    }
    if (id.empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    v1::GetJobRequest request;
    request.set_id(id);
    v1::Job job;
    auto context = Context();
    const auto start = Clock::now();
    const grpc::Status st = jobs.GetJob(context.get(), request, &job);
    latencies.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    if (!st.ok()) shared.Error("GetJob " + id + ": " + st.error_message());
  }
  std::lock_guard<std::mutex> lock(shared.mutex);
  shared.result.get_job_seconds.insert(shared.result.get_job_seconds.end(), latencies.begin(), latencies.end());
}

}  // namespace

double LoadResult::Percentile(double p) const {
  if (get_job_seconds.empty()) return 0.0;
  std::vector<double> sorted = get_job_seconds;
  std::sort(sorted.begin(), sorted.end());
  const auto at = static_cast<size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(sorted.size() - 1) + 0.5);
  return sorted[at];
}

LoadResult RunLoad(const std::shared_ptr<grpc::Channel>& channel, const LoadOptions& options) {
  std::vector<std::string> contents;
  for (const auto& file : options.files) contents.push_back(ReadFile(file));
  auto datasets = v1::DatasetService::NewStub(channel);
  auto jobs = v1::JobService::NewStub(channel);
  Shared shared;
  const auto start = Clock::now();
  std::vector<std::thread> pollers;
  for (int i = 0; i < options.pollers; ++i) {
    pollers.emplace_back([&, i] { Poller(*jobs, shared, 1234u + static_cast<unsigned>(i)); });
  }
  std::vector<std::thread> clients;
  for (int i = 0; i < options.clients; ++i) {
    const std::string& bytes = contents[static_cast<size_t>(i) % contents.size()];
    clients.emplace_back([&, i] { Client(i, *datasets, *jobs, bytes, options.chunk_bytes, shared); });
  }
  for (auto& t : clients) t.join();
  shared.done = true;
  for (auto& t : pollers) t.join();
  LoadResult result = std::move(shared.result);
  result.total_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (result.uploads_ok > 0) {
    result.upload_seconds = std::chrono::duration<double>(shared.last_upload_end - shared.first_upload_start).count();
  }
  return result;
}

uint64_t PeakRssBytes(int pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream fields(line.substr(6));
      uint64_t kb = 0;
      fields >> kb;
      return kb * 1024;
    }
  }
  return 0;
}

}  // namespace asbuilt::testing
