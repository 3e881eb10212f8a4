#include "clients/cli/seeds_shorthand.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "clients/cli/job_request.h"

namespace asbuilt::cli {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(SeedShorthand, ObjectsBecomeOneObjectGroupPerPipeKeepingGeoreferencedDigits) {
  std::vector<v1::SeedGroup> seeds;
  ASSERT_TRUE(ParseSeedsJson(R"({"objects": [{"id": "P7", "picks": [[500001.2345, 4000002.5, 101.0], [500003, 4000002.5, 101]]},
                                             {"id": "P8", "picks": [[1, 2, 3]]}]})",
                             "picks.json", &seeds)
                  .ok());
  ASSERT_EQ(seeds.size(), 2u);
  EXPECT_EQ(seeds[0].object_id(), "P7");
  EXPECT_EQ(seeds[0].role(), v1::SEED_ROLE_OBJECT);
  ASSERT_EQ(seeds[0].points_size(), 2);
  EXPECT_DOUBLE_EQ(seeds[0].points(0).x(), 500001.2345);
  EXPECT_DOUBLE_EQ(seeds[0].points(1).x(), 500003.0);
  EXPECT_EQ(seeds[1].object_id(), "P8");
  EXPECT_EQ(seeds[1].points_size(), 1);
}

TEST(SeedShorthand, GroundAndComponentBecomeTheTwoDualSeeds) {
  std::vector<v1::SeedGroup> seeds;
  ASSERT_TRUE(ParseSeedsJson(R"({"ground": [10, 20, 0.01], "component": [11.5, 20, 1.2]})", "s.json", &seeds).ok());
  ASSERT_EQ(seeds.size(), 2u);
  EXPECT_EQ(seeds[0].role(), v1::SEED_ROLE_GROUND);
  EXPECT_EQ(seeds[1].role(), v1::SEED_ROLE_COMPONENT);
  EXPECT_DOUBLE_EQ(seeds[1].points(0).z(), 1.2);
}

TEST(SeedShorthand, MalformedFilesNameTheElement) {
  std::vector<v1::SeedGroup> seeds;
  auto message = [&](const char* json) { return ParseSeedsJson(json, "s.json", &seeds).error_message(); };
  EXPECT_THAT(message(R"({"objects": [{"id": "P1", "picks": [[1, 2]]}]})"),
              AllOf(HasSubstr("s.json: objects[0].picks[0]"), HasSubstr("3 finite numbers")));
  EXPECT_THAT(message(R"({"objects": [{"id": "P1", "picks": []}]})"), HasSubstr("objects[0].picks"));
  EXPECT_THAT(message(R"({"objects": [{"picks": [[1, 2, 3]]}]})"), HasSubstr("objects[0].id"));
  EXPECT_THAT(message(R"({"objects": [{"id": "P1", "pick": [[1, 2, 3]]}]})"), HasSubstr("unknown key 'pick'"));
  EXPECT_THAT(message(R"({"objects": {"id": "P1"}})"), HasSubstr("objects: expected an array"));
  EXPECT_THAT(message(R"({"ground": [1, 2, "z"]})"), HasSubstr("s.json: ground"));
  EXPECT_THAT(message(R"({"ground": [1, 2, 3], "objects": []})"), HasSubstr("not both"));
  EXPECT_THAT(message(R"({"seeds": []})"), AllOf(HasSubstr("s.json: seeds"), HasSubstr("unknown key")));
  EXPECT_EQ(ParseSeedsJson(R"({"component": [1, 2, 1e999]})", "s.json", &seeds).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace asbuilt::cli
