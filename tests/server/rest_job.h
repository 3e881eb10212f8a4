// A job over REST/JSON as a plant system submits it: POST /v1/jobs, follow
// GET /v1/jobs/{id}:watch to the end, then GET its report.json. Include
// after running_server.h (Eigen before httplib.h).
#pragma once

#include <gtest/gtest.h>
#include <httplib.h>

#include <nlohmann/json.hpp>
#include <string>

namespace asbuilt::testing {

// The job's report.json; an empty json (and a test failure) when a step fails.
inline nlohmann::json SubmitOverRestAndGetReport(int http_port, const nlohmann::json& submit) {
  httplib::Client http("127.0.0.1", http_port);
  http.set_read_timeout(120, 0);
  auto submitted = http.Post("/v1/jobs", submit.dump(), "application/json");
  EXPECT_TRUE(submitted && submitted->status == 200) << (submitted ? submitted->body : "no answer");
  if (!submitted || submitted->status != 200) return {};
  const std::string id = nlohmann::json::parse(submitted->body).at("id");
  auto watched = http.Get("/v1/jobs/" + id + ":watch");
  EXPECT_TRUE(watched && watched->status == 200);
  if (watched) {
    EXPECT_NE(watched->body.find("JOB_STATE_SUCCEEDED"), std::string::npos) << watched->body;
  }
  auto report = http.Get("/v1/jobs/" + id + "/artifacts/report.json");
  EXPECT_TRUE(report && report->status == 200);
  return report && report->status == 200 ? nlohmann::json::parse(report->body) : nlohmann::json{};
}

}  // namespace asbuilt::testing
