// `asbuilt datasets`, `dataset ID`, `delete ID`, `download ID --out FILE`.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "clients/cli/artifact_fetch.h"
#include "clients/cli/command_support.h"
#include "clients/cli/commands.h"
#include "clients/cli/dataset_upload.h"
#include "clients/cli/output_format.h"

namespace asbuilt::cli {
namespace {

struct ListFlags {
  std::string kind;
  std::string name_prefix;
  int limit = 0;  // 0 = all
};

void Print(const std::string& text) { std::fputs(text.c_str(), stdout); }

// Pages through ListDatasets until `limit` datasets or the last page.
grpc::Status ListAll(ClientConnection& connection, const ListFlags& flags, v1::ListDatasetsResponse* all) {
  v1::ListDatasetsRequest request;
  if (!flags.kind.empty()) {
    v1::DatasetKind kind;
    if (grpc::Status status = ParseDatasetKind(flags.kind, &kind); !status.ok()) return status;
    request.set_kind(kind);
  }
  request.set_name_prefix(flags.name_prefix);
  const int page_size = flags.limit > 0 ? std::min(flags.limit, 1000) : 200;
  while (true) {
    request.set_page_size(page_size);
    grpc::ClientContext context;
    connection.PrepareUnary(&context);
    v1::ListDatasetsResponse page;
    if (grpc::Status status = connection.datasets().ListDatasets(&context, request, &page); !status.ok()) return status;
    for (v1::Dataset& dataset : *page.mutable_datasets()) {
      if (flags.limit > 0 && all->datasets_size() >= flags.limit) return grpc::Status::OK;
      *all->add_datasets() = std::move(dataset);
    }
    if (page.next_page_token().empty()) return grpc::Status::OK;
    request.set_page_token(page.next_page_token());
  }
}

int RunList(const GlobalOptions& global, const ListFlags& flags) {
  return WithConnection(global, [&](ClientConnection& connection) {
    v1::ListDatasetsResponse all;
    if (grpc::Status status = ListAll(connection, flags, &all); !status.ok()) return ReportFailure(status);
    if (global.json) {
      PrintJson(all);
      return 0;
    }
    Print(DatasetTableHeader() + "\n");
    for (const v1::Dataset& dataset : all.datasets()) Print(DatasetTableRow(dataset) + "\n");
    return 0;
  });
}

int RunGet(const GlobalOptions& global, const std::string& id) {
  return WithConnection(global, [&](ClientConnection& connection) {
    grpc::ClientContext context;
    connection.PrepareUnary(&context);
    v1::GetDatasetRequest request;
    request.set_id(id);
    v1::Dataset dataset;
    if (grpc::Status status = connection.datasets().GetDataset(&context, request, &dataset); !status.ok()) {
      return ReportFailure(status);
    }
    if (global.json) {
      PrintJson(dataset);
    } else {
      Print(DatasetDetails(dataset));
    }
    return 0;
  });
}

int RunDelete(const GlobalOptions& global, const std::string& id) {
  return WithConnection(global, [&](ClientConnection& connection) {
    grpc::ClientContext context;
    connection.PrepareUnary(&context);
    v1::DeleteDatasetRequest request;
    request.set_id(id);
    v1::DeleteDatasetResponse response;
    if (grpc::Status status = connection.datasets().DeleteDataset(&context, request, &response); !status.ok()) {
      return ReportFailure(status);
    }
    if (global.json) {
      PrintJsonText(nlohmann::json{{"id", id}, {"deleted", true}}.dump(2));
    } else {
      Print(fmt::format("deleted {}\n", id));
    }
    return 0;
  });
}

int RunDownload(const GlobalOptions& global, const std::string& id, const std::string& out) {
  return WithConnection(global, [&](ClientConnection& connection) {
    v1::Artifact listed;
    if (grpc::Status status = DownloadDatasetFile(connection, id, out, global.progress_mode(), &listed); !status.ok()) {
      return ReportFailure(status);
    }
    if (global.json) {
      PrintJsonText(nlohmann::json{{"id", id}, {"path", out}, {"sizeBytes", std::to_string(listed.size_bytes())},
                                   {"sha256", listed.sha256()}}
                        .dump(2));
    } else {
      Print(fmt::format("{}\n", out));
    }
    return 0;
  });
}

}  // namespace

void AddDatasetCommands(CLI::App& app, CommandContext& context) {
  auto list = std::make_shared<ListFlags>();
  CLI::App* datasets = app.add_subcommand("datasets", "list datasets (newest first)");
  datasets->add_option("--kind", list->kind, "only this kind")
      ->check(CLI::IsMember({"point_cloud", "image_set", "design_model", "pipe_catalog"}));
  datasets->add_option("--name-prefix", list->name_prefix, "only names starting with this");
  datasets->add_option("--limit", list->limit, "at most this many (0 = all)")->check(CLI::NonNegativeNumber);
  datasets->callback([list, &context] { context.action = [list, &context] { return RunList(context.global, *list); }; });

  auto id = std::make_shared<std::string>();
  CLI::App* dataset = app.add_subcommand("dataset", "show one dataset and its metadata");
  dataset->add_option("id", *id, "dataset id (ds_...)")->required();
  dataset->callback([id, &context] { context.action = [id, &context] { return RunGet(context.global, *id); }; });

  auto delete_id = std::make_shared<std::string>();
  CLI::App* remove = app.add_subcommand("delete", "delete a dataset");
  remove->add_option("id", *delete_id, "dataset id (ds_...)")->required();
  remove->callback([delete_id, &context] {
    context.action = [delete_id, &context] { return RunDelete(context.global, *delete_id); };
  });

  auto download_id = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  CLI::App* download = app.add_subcommand("download", "download a dataset's file (checked by SHA-256, resumable)");
  download->add_option("id", *download_id, "dataset id (ds_...)")->required();
  download->add_option("--out,-o", *out, "the file to write")->required();
  download->callback([download_id, out, &context] {
    context.action = [download_id, out, &context] { return RunDownload(context.global, *download_id, *out); };
  });
}

}  // namespace asbuilt::cli
