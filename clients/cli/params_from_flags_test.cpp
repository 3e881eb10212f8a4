#include "clients/cli/params_from_flags.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "asbuilt/v1/job_params.pb.h"

namespace asbuilt::cli {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

grpc::Status Set(std::string_view assignment, google::protobuf::Message* message) {
  return ApplyFieldAssignment(assignment, message);
}

TEST(ParamsFromFlags, SetsTopLevelScalarsOfEachType) {
  v1::PreprocessParams params;
  ASSERT_TRUE(Set("voxel_size=0.01", &params).ok());
  ASSERT_TRUE(Set("remove_duplicates=true", &params).ok());
  ASSERT_TRUE(Set("morton_sort=on", &params).ok());
  EXPECT_DOUBLE_EQ(params.voxel_size(), 0.01);
  EXPECT_TRUE(params.remove_duplicates());
  EXPECT_TRUE(params.morton_sort());
  ASSERT_TRUE(Set("remove_duplicates=0", &params).ok());
  EXPECT_FALSE(params.remove_duplicates());

  v1::BimUpdateParams bim;
  ASSERT_TRUE(Set("registration.icp_max_iterations=4000000000", &bim).ok());  // uint32 above INT32_MAX
  EXPECT_EQ(bim.registration().icp_max_iterations(), 4000000000u);
  v1::DbscanParams dbscan;
  ASSERT_TRUE(Set("min_cluster_size=10000000000", &dbscan).ok());  // uint64
  EXPECT_EQ(dbscan.min_cluster_size(), 10000000000u);
}

TEST(ParamsFromFlags, SetsNestedFieldsByProtoOrJsonName) {
  v1::PreprocessParams params;
  ASSERT_TRUE(Set("outliers.k=30", &params).ok());
  ASSERT_TRUE(Set("outliers.stdRatio=1.5", &params).ok());
  EXPECT_EQ(params.outliers().k(), 30);
  EXPECT_DOUBLE_EQ(params.outliers().std_ratio(), 1.5);
  ASSERT_TRUE(Set("normals.viewpoint.z=12.5", &params).ok());
  EXPECT_DOUBLE_EQ(params.normals().viewpoint().z(), 12.5);
}

TEST(ParamsFromFlags, EnumsByShortOrFullNameInAnyCaseOrByNumber) {
  v1::PreprocessParams params;
  ASSERT_TRUE(Set("normals.mode=knn", &params).ok());
  EXPECT_EQ(params.normals().mode(), v1::NORMALS_MODE_KNN);
  ASSERT_TRUE(Set("normals.mode=NORMALS_MODE_RADIUS", &params).ok());
  EXPECT_EQ(params.normals().mode(), v1::NORMALS_MODE_RADIUS);
  ASSERT_TRUE(Set("output_format=Las", &params).ok());
  EXPECT_EQ(params.output_format(), v1::CLOUD_FORMAT_LAS);
  ASSERT_TRUE(Set("output_format=2", &params).ok());
  EXPECT_EQ(params.output_format(), v1::CLOUD_FORMAT_PCD);
}

TEST(ParamsFromFlags, UnknownEnumNameListsTheValidOnes) {
  v1::PreprocessParams params;
  grpc::Status status = Set("normals.mode=fastest", &params);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(),
              AllOf(HasSubstr("normals.mode"), HasSubstr("'fastest'"), HasSubstr("none, auto, knn, radius")));
  EXPECT_EQ(Set("output_format=7", &params).error_code(), grpc::StatusCode::INVALID_ARGUMENT);  // no such number
}

TEST(ParamsFromFlags, UnknownFieldNamesItAndListsTheValidFieldsAtThatLevel) {
  v1::PreprocessParams params;
  grpc::Status status = Set("voxel=0.01", &params);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("unknown field 'voxel'"), HasSubstr("asbuilt.v1.PreprocessParams"),
                                            HasSubstr("voxel_size"), HasSubstr("morton_sort")));
  status = Set("outliers.kk=3", &params);
  EXPECT_THAT(status.error_message(), AllOf(HasSubstr("unknown field 'kk'"), HasSubstr("outliers"),
                                            HasSubstr("StatisticalOutlierParams"), HasSubstr("k, std_ratio")));
}

TEST(ParamsFromFlags, BadValuesNameTheFieldAndTheType) {
  v1::PreprocessParams params;
  EXPECT_THAT(Set("outliers.k=3x", &params).error_message(), AllOf(HasSubstr("outliers.k"), HasSubstr("int32")));
  EXPECT_THAT(Set("outliers.k=99999999999", &params).error_message(), HasSubstr("int32"));  // out of range
  EXPECT_THAT(Set("outliers.k=", &params).error_message(), HasSubstr("outliers.k"));
  EXPECT_THAT(Set("voxel_size=abc", &params).error_message(), HasSubstr("finite number"));
  EXPECT_THAT(Set("voxel_size=nan", &params).error_message(), HasSubstr("finite number"));
  EXPECT_THAT(Set("voxel_size=inf", &params).error_message(), HasSubstr("finite number"));
  EXPECT_THAT(Set("voxel_size=0.01m", &params).error_message(), HasSubstr("voxel_size"));
  EXPECT_THAT(Set("remove_outliers=maybe", &params).error_message(), HasSubstr("not a bool"));
  v1::BimUpdateParams bim;
  EXPECT_THAT(Set("registration.icp_max_iterations=-1", &bim).error_message(), HasSubstr("uint32"));
  // Nothing was changed by the failures.
  EXPECT_EQ(params.outliers().k(), 0);
  EXPECT_EQ(params.voxel_size(), 0.0);
}

TEST(ParamsFromFlags, MalformedAssignmentsAndPaths) {
  v1::PreprocessParams params;
  EXPECT_THAT(Set("voxel_size", &params).error_message(), HasSubstr("expected FIELD=VALUE"));
  EXPECT_THAT(Set("=1", &params).error_message(), HasSubstr("empty field name"));
  EXPECT_THAT(Set("outliers..k=1", &params).error_message(), HasSubstr("empty field name"));
  EXPECT_THAT(Set("voxel_size.x=1", &params).error_message(), HasSubstr("'voxel_size' is a double"));
  EXPECT_THAT(Set("outliers[0].k=1", &params).error_message(), HasSubstr("not a list"));
  EXPECT_THAT(Set("outliers=3", &params).error_message(),
              AllOf(HasSubstr("is a message"), HasSubstr("k, std_ratio")));
}

TEST(ParamsFromFlags, RepeatedScalarsAppendOrReplaceByIndexOrByJsonList) {
  v1::FitPipesParams params;
  ASSERT_TRUE(Set("standards=ASME B36.10M", &params).ok());
  ASSERT_TRUE(Set("standards=EN 10220", &params).ok());
  ASSERT_EQ(params.standards_size(), 2);
  EXPECT_EQ(params.standards(1), "EN 10220");
  ASSERT_TRUE(Set("standards[0]=site", &params).ok());
  EXPECT_EQ(params.standards(0), "site");
  EXPECT_THAT(Set("standards[5]=x", &params).error_message(), HasSubstr("beyond the end"));
  ASSERT_TRUE(Set(R"(standards=["A", "B", "C"])", &params).ok());
  ASSERT_EQ(params.standards_size(), 3);
  EXPECT_EQ(params.standards(2), "C");
}

TEST(ParamsFromFlags, RepeatedMessagesByIndexAndAsJson) {
  v1::MeasureParams params;
  ASSERT_TRUE(Set("tolerances.rules[0].kind=edge_length", &params).ok());
  ASSERT_TRUE(Set("tolerances.rules[0].plus=0.005", &params).ok());
  ASSERT_TRUE(Set("tolerances.rules[1].kind=angle", &params).ok());
  ASSERT_EQ(params.tolerances().rules_size(), 2);
  EXPECT_EQ(params.tolerances().rules(0).kind(), v1::DIMENSION_KIND_EDGE_LENGTH);
  EXPECT_DOUBLE_EQ(params.tolerances().rules(0).plus(), 0.005);
  EXPECT_EQ(params.tolerances().rules(1).kind(), v1::DIMENSION_KIND_ANGLE);
  EXPECT_THAT(Set("tolerances.rules[3].kind=angle", &params).error_message(), HasSubstr("beyond the end"));
  EXPECT_THAT(Set("tolerances.rules.kind=angle", &params).error_message(), HasSubstr("is a list"));
  // A whole element as JSON appended, then the whole table replaced.
  ASSERT_TRUE(Set(R"(tolerances.rules={"kind": "DIMENSION_KIND_FACE_DISTANCE", "plus": 0.01})", &params).ok());
  ASSERT_EQ(params.tolerances().rules_size(), 3);
  EXPECT_DOUBLE_EQ(params.tolerances().rules(2).plus(), 0.01);
  ASSERT_TRUE(Set(R"(tolerances={"standard": "site", "rules": [{"kind": "DIMENSION_KIND_ANGLE", "plus": 1}]})", &params).ok());
  ASSERT_EQ(params.tolerances().rules_size(), 1);
  EXPECT_EQ(params.tolerances().standard(), "site");
  EXPECT_THAT(Set(R"(tolerances={"rulez": []})", &params).error_message(), HasSubstr("not valid JSON"));
  EXPECT_EQ(params.tolerances().rules_size(), 1);  // unchanged by the failure
}

TEST(ParamsFromFlags, JobInputsAndPointsHaveShorthands) {
  v1::BimUpdateParams bim;
  ASSERT_TRUE(Set("design=ds_0123", &bim).ok());
  EXPECT_EQ(bim.design().dataset_id(), "ds_0123");
  ASSERT_TRUE(Set("design=job_7:model.ifc", &bim).ok());
  EXPECT_EQ(bim.design().artifact().job_id(), "job_7");
  EXPECT_EQ(bim.design().artifact().artifact_name(), "model.ifc");
  EXPECT_THAT(Set("design=model.ifc", &bim).error_message(), AllOf(HasSubstr("design"), HasSubstr("ds_")));
  ASSERT_TRUE(Set("design.dataset_id=ds_9", &bim).ok());  // the oneof by field name works too
  EXPECT_EQ(bim.design().dataset_id(), "ds_9");

  v1::PreprocessParams params;
  ASSERT_TRUE(Set("normals.viewpoint=500000.25,4000000.5,101", &params).ok());
  EXPECT_DOUBLE_EQ(params.normals().viewpoint().x(), 500000.25);  // georeferenced: doubles, no shift
  EXPECT_DOUBLE_EQ(params.normals().viewpoint().y(), 4000000.5);
  EXPECT_DOUBLE_EQ(params.normals().viewpoint().z(), 101.0);
  EXPECT_THAT(Set("normals.viewpoint=1,2", &params).error_message(), HasSubstr("x,y,z"));
  EXPECT_THAT(Set("normals.viewpoint=1,2,3,4", &params).error_message(), HasSubstr("x,y,z"));
  EXPECT_THAT(Set("normals.viewpoint=1,b,3", &params).error_message(), HasSubstr("'b'"));
}

TEST(ParamsFromFlags, DescribeListsEveryLeafPathWithItsType) {
  const std::string text = DescribeFieldPaths(*v1::PreprocessParams::descriptor());
  EXPECT_THAT(text, HasSubstr("voxel_size"));
  EXPECT_THAT(text, HasSubstr("outliers.k "));
  EXPECT_THAT(text, HasSubstr("normals.mode"));
  EXPECT_THAT(text, HasSubstr("enum none|auto|knn|radius"));
  EXPECT_THAT(text, HasSubstr("normals.viewpoint"));
  const std::string measure = DescribeFieldPaths(*v1::MeasureParams::descriptor());
  EXPECT_THAT(measure, HasSubstr("tolerances.rules[i].kind"));
  EXPECT_THAT(measure, HasSubstr("design"));
}

}  // namespace
}  // namespace asbuilt::cli
