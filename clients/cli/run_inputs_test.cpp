#include "clients/cli/run_inputs.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace asbuilt::cli {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

v1::DatasetKind KindOf(std::string_view text) {
  RunInput input;
  return ParseRunInput(text, &input).ok() ? input.kind : v1::DATASET_KIND_UNSPECIFIED;
}

TEST(RunInputs, KindsFromExtensionsInAnyCase) {
  for (const char* name : {"a.ply", "b.LAS", "c.pcd", "d.xyz", "e.txt", "f.csv", "dir.d/g.Ply"}) {
    EXPECT_EQ(KindOf(name), v1::DATASET_KIND_POINT_CLOUD) << name;
  }
  for (const char* name : {"p.tar", "p.tgz", "p.TAR.GZ", "p.zip"}) EXPECT_EQ(KindOf(name), v1::DATASET_KIND_IMAGE_SET) << name;
  EXPECT_EQ(KindOf("model.ifc"), v1::DATASET_KIND_DESIGN_MODEL);
}

TEST(RunInputs, ExplicitKindWinsAndUnknownNamesNeedOne) {
  RunInput input;
  ASSERT_TRUE(ParseRunInput("design_model:dims.json", &input).ok());
  EXPECT_EQ(input.kind, v1::DATASET_KIND_DESIGN_MODEL);
  EXPECT_EQ(input.file, "dims.json");
  ASSERT_TRUE(ParseRunInput("pipe_catalog:sizes.csv", &input).ok());
  EXPECT_EQ(input.kind, v1::DATASET_KIND_PIPE_CATALOG);
  ASSERT_TRUE(ParseRunInput("point_cloud:scan.bin", &input).ok());
  EXPECT_EQ(input.kind, v1::DATASET_KIND_POINT_CLOUD);
  grpc::Status status = ParseRunInput("dims.json", &input);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("dims.json"), HasSubstr("KIND:FILE"), HasSubstr("design_model")));
  EXPECT_FALSE(ParseRunInput("point_cloud:", &input).ok());
  // A colon that does not follow a kind is part of the file name.
  ASSERT_TRUE(ParseRunInput("c:scan.ply", &input).ok());
  EXPECT_EQ(input.file, "c:scan.ply");
}

TEST(RunInputs, PrimaryAndSecondaryPlacement) {
  InputPlacement placement;
  std::vector<RunInput> inputs = {{"model.ifc", v1::DATASET_KIND_DESIGN_MODEL}, {"scan.ply", v1::DATASET_KIND_POINT_CLOUD}};
  ASSERT_TRUE(PlaceRunInputs(v1::JOB_TYPE_BIM_UPDATE, inputs, &placement).ok());
  EXPECT_EQ(placement.primary, 1u);
  ASSERT_EQ(placement.secondary.size(), 1u);
  EXPECT_EQ(placement.secondary[0], (std::pair<size_t, std::string>{0, "design"}));
  ASSERT_TRUE(PlaceRunInputs(v1::JOB_TYPE_MEASURE, inputs, &placement).ok());

  std::vector<RunInput> pipes = {{"scan.ply", v1::DATASET_KIND_POINT_CLOUD}, {"sizes.csv", v1::DATASET_KIND_PIPE_CATALOG}};
  ASSERT_TRUE(PlaceRunInputs(v1::JOB_TYPE_FIT_PIPES, pipes, &placement).ok());
  EXPECT_EQ(placement.secondary[0].second, "site_catalog");

  std::vector<RunInput> photos = {{"flight.zip", v1::DATASET_KIND_IMAGE_SET}};
  ASSERT_TRUE(PlaceRunInputs(v1::JOB_TYPE_RECONSTRUCT, photos, &placement).ok());
}

TEST(RunInputs, MisplacedInputsAreRefusedNamingTheFiles) {
  InputPlacement placement;
  grpc::Status status = PlaceRunInputs(v1::JOB_TYPE_PREPROCESS, {{"a.ply", v1::DATASET_KIND_POINT_CLOUD},
                                                                 {"b.ply", v1::DATASET_KIND_POINT_CLOUD}},
                                       &placement);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("a.ply"), HasSubstr("b.ply"), HasSubstr("one point_cloud")));
  status = PlaceRunInputs(v1::JOB_TYPE_PREPROCESS, {{"m.ifc", v1::DATASET_KIND_DESIGN_MODEL}}, &placement);
  EXPECT_THAT(status.error_message(), HasSubstr("m.ifc"));
  status = PlaceRunInputs(v1::JOB_TYPE_PREPROCESS,
                          {{"a.ply", v1::DATASET_KIND_POINT_CLOUD}, {"m.ifc", v1::DATASET_KIND_DESIGN_MODEL}}, &placement);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("m.ifc"), HasSubstr("no place in a preprocess job")));
  status = PlaceRunInputs(v1::JOB_TYPE_RECONSTRUCT, {{"a.ply", v1::DATASET_KIND_POINT_CLOUD}}, &placement);
  EXPECT_THAT(status.error_message(), HasSubstr("no place in a reconstruct job"));
  status = PlaceRunInputs(v1::JOB_TYPE_SEGMENT, {}, &placement);
  EXPECT_THAT(status.error_message(), HasSubstr("segment needs a point_cloud input"));
  status = PlaceRunInputs(v1::JOB_TYPE_BIM_UPDATE,
                          {{"a.ply", v1::DATASET_KIND_POINT_CLOUD}, {"m.ifc", v1::DATASET_KIND_DESIGN_MODEL},
                           {"n.ifc", v1::DATASET_KIND_DESIGN_MODEL}},
                          &placement);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("m.ifc"), HasSubstr("n.ifc")));
}

TEST(RunInputs, SecondaryInputFillsTheParameterOnce) {
  v1::SubmitJobRequest request;
  request.set_type(v1::JOB_TYPE_BIM_UPDATE);
  ASSERT_TRUE(SetSecondaryInput("design", "ds_1", &request).ok());
  EXPECT_EQ(request.params().bim_update().design().dataset_id(), "ds_1");
  EXPECT_THAT(SetSecondaryInput("design", "ds_2", &request).error_message(), HasSubstr("given twice"));
  EXPECT_FALSE(SetSecondaryInput("nope", "ds_2", &request).ok());
}

}  // namespace
}  // namespace asbuilt::cli
