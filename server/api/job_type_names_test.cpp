#include "server/api/job_type_names.h"

#include <gtest/gtest.h>

namespace asbuilt::api {
namespace {

TEST(JobTypeNames, RoundTripEveryType) {
  EXPECT_EQ(JobTypeName(v1::JOB_TYPE_FIT_PIPES), "fit_pipes");
  EXPECT_EQ(JobTypeName(v1::JOB_TYPE_BIM_UPDATE), "bim_update");
  EXPECT_EQ(JobTypeName(v1::JOB_TYPE_UNSPECIFIED), "");
  EXPECT_EQ(JobTypeName(static_cast<v1::JobType>(99)), "");
  for (auto type : {v1::JOB_TYPE_RECONSTRUCT, v1::JOB_TYPE_PREPROCESS, v1::JOB_TYPE_SEGMENT, v1::JOB_TYPE_FIT_PIPES,
                    v1::JOB_TYPE_MEASURE, v1::JOB_TYPE_BIM_UPDATE}) {
    EXPECT_EQ(ParseJobTypeName(JobTypeName(type)), type);
  }
  EXPECT_EQ(ParseJobTypeName("unspecified"), v1::JOB_TYPE_UNSPECIFIED);
  EXPECT_EQ(ParseJobTypeName("FIT_PIPES"), v1::JOB_TYPE_UNSPECIFIED);
  EXPECT_EQ(AllJobTypeNames(), "reconstruct, preprocess, segment, fit_pipes, measure, bim_update");
}

}  // namespace
}  // namespace asbuilt::api
