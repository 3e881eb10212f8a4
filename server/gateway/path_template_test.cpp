#include "server/gateway/path_template.h"

#include <gtest/gtest.h>

namespace asbuilt::gateway {
namespace {

PathTemplate MustParse(const char* text) {
  Result<PathTemplate> parsed = PathTemplate::Parse(text);
  EXPECT_TRUE(parsed.ok()) << text;
  return std::move(parsed.value());
}

TEST(PathTemplate, LiteralPathMatchesOnlyItself) {
  const PathTemplate jobs = MustParse("/v1/jobs");
  ASSERT_TRUE(jobs.Match("/v1/jobs").has_value());
  EXPECT_TRUE(jobs.Match("/v1/jobs")->empty());
  EXPECT_FALSE(jobs.Match("/v1/jobs/").has_value());
  EXPECT_FALSE(jobs.Match("/v1/job").has_value());
  EXPECT_FALSE(jobs.Match("/v1/jobs/x").has_value());
  EXPECT_FALSE(jobs.Match("v1/jobs").has_value());
  EXPECT_FALSE(jobs.Match("").has_value());
}

TEST(PathTemplate, VariablesBindWholeSegmentsInOrder) {
  const PathTemplate artifact = MustParse("/v1/jobs/{job_id}/artifacts/{name}");
  const auto bindings = artifact.Match("/v1/jobs/job_7/artifacts/report.json");
  ASSERT_TRUE(bindings.has_value());
  ASSERT_EQ(bindings->size(), 2u);
  EXPECT_EQ((*bindings)[0], (std::pair<std::string, std::string>("job_id", "job_7")));
  EXPECT_EQ((*bindings)[1], (std::pair<std::string, std::string>("name", "report.json")));
  EXPECT_FALSE(artifact.Match("/v1/jobs//artifacts/report.json").has_value());  // empty variable
  EXPECT_FALSE(artifact.Match("/v1/jobs/j/artifacts").has_value());
  EXPECT_FALSE(artifact.Match("/v1/jobs/j/artifacts/a/b").has_value());
}

TEST(PathTemplate, VerbSeparatesOtherwiseEqualPaths) {
  const PathTemplate get = MustParse("/v1/jobs/{id}");
  const PathTemplate cancel = MustParse("/v1/jobs/{id}:cancel");
  EXPECT_FALSE(get.Match("/v1/jobs/j1:cancel").has_value());  // never id "j1:cancel"
  const auto bound = cancel.Match("/v1/jobs/j1:cancel");
  ASSERT_TRUE(bound.has_value());
  EXPECT_EQ((*bound)[0].second, "j1");
  EXPECT_FALSE(cancel.Match("/v1/jobs/j1").has_value());
  EXPECT_FALSE(cancel.Match("/v1/jobs/j1:watch").has_value());
  EXPECT_FALSE(cancel.Match("/v1/jobs/:cancel").has_value());  // empty id
}

TEST(PathTemplate, MalformedTemplatesAreInvalidArgumentNamingThem) {
  for (const char* bad : {"", "v1/jobs", "/v1//jobs", "/v1/{id", "/v1/x{id}", "/v1/jobs:x/{id}", "/v1/{}",
                          "/v1/{a b}", "/v1/jobs/{id}:"}) {
    Result<PathTemplate> parsed = PathTemplate::Parse(bad);
    ASSERT_FALSE(parsed.ok()) << bad;
    EXPECT_EQ(parsed.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(parsed.error().message.find(bad), std::string::npos) << parsed.error().message;
  }
}

}  // namespace
}  // namespace asbuilt::gateway
