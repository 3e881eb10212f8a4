#include "server/api/job_validation.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

#include "asbuilt/v1/jobs.pb.h"

namespace asbuilt::api {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

v1::Vec3d Point(double x, double y, double z) {
  v1::Vec3d p;
  p.set_x(x);
  p.set_y(y);
  p.set_z(z);
  return p;
}

void AddSeed(v1::SubmitJobRequest& r, v1::SeedRole role, const std::string& id, int picks) {
  v1::SeedGroup* group = r.add_seeds();
  group->set_role(role);
  group->set_object_id(id);
  // Georeferenced picks (UTM-sized) are normal input.
  for (int i = 0; i < picks; ++i) *group->add_points() = Point(500000.25 + i, 4000000.5, 12.75);
}

// The smallest valid request of each type; each test breaks one thing.
v1::SubmitJobRequest Valid(v1::JobType type) {
  v1::SubmitJobRequest r;
  r.set_type(type);
  r.add_inputs()->set_dataset_id("ds_0123456789abcdef0123456789abcdef");
  switch (type) {
    case v1::JOB_TYPE_PREPROCESS:
      r.mutable_params()->mutable_preprocess()->set_voxel_size(0.01);
      break;
    case v1::JOB_TYPE_FIT_PIPES:
      AddSeed(r, v1::SEED_ROLE_OBJECT, "P7", 2);
      break;
    case v1::JOB_TYPE_MEASURE:
      AddSeed(r, v1::SEED_ROLE_GROUND, "ground", 1);
      AddSeed(r, v1::SEED_ROLE_COMPONENT, "component", 1);
      break;
    case v1::JOB_TYPE_BIM_UPDATE:
      r.mutable_params()->mutable_bim_update()->mutable_design()->set_dataset_id("ds_design");
      break;
    default:
      break;
  }
  return r;
}

constexpr v1::JobType kAllTypes[] = {v1::JOB_TYPE_RECONSTRUCT, v1::JOB_TYPE_PREPROCESS, v1::JOB_TYPE_SEGMENT,
                                     v1::JOB_TYPE_FIT_PIPES,   v1::JOB_TYPE_MEASURE,    v1::JOB_TYPE_BIM_UPDATE};

// Expects kInvalidArgument whose message starts with `path` + ": " and
// contains `reason`.
void ExpectInvalid(const v1::SubmitJobRequest& r, const std::string& path, const std::string& reason) {
  const Status status = ValidateJobParams(r);
  ASSERT_FALSE(status.ok()) << "accepted; expected " << path << ": " << reason;
  EXPECT_EQ(status.error().code, ErrorCode::kInvalidArgument);
  const std::string& message = status.error().message;
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(reason), std::string::npos) << message;
}

// Applies `mutate` to a valid request of `type` and expects the error.
void ExpectInvalidAfter(v1::JobType type, const std::function<void(v1::SubmitJobRequest&)>& mutate,
                        const std::string& path, const std::string& reason) {
  v1::SubmitJobRequest r = Valid(type);
  mutate(r);
  SCOPED_TRACE(r.ShortDebugString());
  ExpectInvalid(r, path, reason);
}

void ExpectValid(const v1::SubmitJobRequest& r) {
  const Status status = ValidateJobParams(r);
  EXPECT_TRUE(status.ok()) << r.ShortDebugString() << "\n" << status.error().message;
}

TEST(ValidateJobParams, MinimalRequestOfEveryTypeIsValid) {
  for (v1::JobType type : kAllTypes) {
    SCOPED_TRACE(v1::JobType_Name(type));
    ExpectValid(Valid(type));
  }
}

TEST(ValidateJobParams, TypeMustBeSetKnownAndMatchTheParams) {
  v1::SubmitJobRequest r = Valid(v1::JOB_TYPE_SEGMENT);
  r.set_type(v1::JOB_TYPE_UNSPECIFIED);
  ExpectInvalid(r, "type", "required");
  r.set_type(static_cast<v1::JobType>(42));  // a newer client's type
  ExpectInvalid(r, "type", "unknown value 42");

  ExpectInvalidAfter(v1::JOB_TYPE_MEASURE, [](auto& q) { q.mutable_params()->mutable_fit_pipes(); },
                     "params", "holds fit_pipes parameters, but type is measure");
}

TEST(ValidateJobParams, EveryTypeNeedsExactlyOneWellFormedInput) {
  for (v1::JobType type : kAllTypes) {
    SCOPED_TRACE(v1::JobType_Name(type));
    ExpectInvalidAfter(type, [](auto& q) { q.clear_inputs(); }, "inputs", "takes exactly one input");
    ExpectInvalidAfter(type, [](auto& q) { q.add_inputs()->set_dataset_id("ds_2"); }, "inputs", "got 2");
  }
  ExpectInvalidAfter(v1::JOB_TYPE_RECONSTRUCT, [](auto& q) { q.clear_inputs(); }, "inputs", "an IMAGE_SET");
  ExpectInvalidAfter(v1::JOB_TYPE_SEGMENT, [](auto& q) { q.mutable_inputs(0)->clear_dataset_id(); },
                     "inputs[0]", "must name a dataset_id or an artifact");
  ExpectInvalidAfter(v1::JOB_TYPE_SEGMENT, [](auto& q) { q.mutable_inputs(0)->set_dataset_id("../../etc/passwd"); },
                     "inputs[0].dataset_id", "only letters, digits");
  ExpectInvalidAfter(v1::JOB_TYPE_SEGMENT, [](auto& q) { q.mutable_inputs(0)->set_dataset_id(std::string(65, 'a')); },
                     "inputs[0].dataset_id", "at most 64");
  ExpectInvalidAfter(v1::JOB_TYPE_SEGMENT, [](auto& q) { q.mutable_inputs(0)->set_dataset_id(""); },
                     "inputs[0].dataset_id", "required");
}

TEST(ValidateJobParams, AnotherJobsArtifactIsAnInput) {
  v1::SubmitJobRequest r = Valid(v1::JOB_TYPE_MEASURE);
  v1::ArtifactRef* ref = r.mutable_inputs(0)->mutable_artifact();
  ref->set_job_id("job_0123");
  ref->set_artifact_name("dense.ply");
  ExpectValid(r);
  ref->set_artifact_name("../dense.ply");
  ExpectInvalid(r, "inputs[0].artifact.artifact_name", "does not start with '.'");
  ref->set_artifact_name(".hidden");
  ExpectInvalid(r, "inputs[0].artifact.artifact_name", "does not start with '.'");
  ref->set_artifact_name("");
  ExpectInvalid(r, "inputs[0].artifact.artifact_name", "required");
  ref->set_artifact_name("dense.ply");
  ref->set_job_id("job/1");
  ExpectInvalid(r, "inputs[0].artifact.job_id", "only letters");
}

TEST(ValidateJobParams, PriorityAndName) {
  ExpectInvalidAfter(v1::JOB_TYPE_SEGMENT, [](auto& q) { q.set_priority(101); }, "priority", "-100..100");
  ExpectInvalidAfter(v1::JOB_TYPE_SEGMENT, [](auto& q) { q.set_priority(-101); }, "priority", "got -101");
  ExpectInvalidAfter(v1::JOB_TYPE_SEGMENT, [](auto& q) { q.set_name("line\nbreak"); }, "name", "control character");
  ExpectInvalidAfter(v1::JOB_TYPE_SEGMENT, [](auto& q) { q.set_name(std::string(256, 'n')); }, "name", "at most 255");
  v1::SubmitJobRequest r = Valid(v1::JOB_TYPE_SEGMENT);
  r.set_priority(-100);
  r.set_name("Pier 3 cap, north face");
  ExpectValid(r);
}

TEST(ValidateJobParams, TypesWithoutSeedsRefuseThem) {
  for (v1::JobType type : {v1::JOB_TYPE_RECONSTRUCT, v1::JOB_TYPE_PREPROCESS, v1::JOB_TYPE_BIM_UPDATE}) {
    SCOPED_TRACE(v1::JobType_Name(type));
    ExpectInvalidAfter(type, [](auto& q) { AddSeed(q, v1::SEED_ROLE_OBJECT, "x", 1); }, "seeds", "takes no seeds");
  }
}

TEST(ValidateJobParams, SeedPointsMustBeFinite) {
  ExpectInvalidAfter(v1::JOB_TYPE_FIT_PIPES, [](auto& q) { q.mutable_seeds(0)->mutable_points(1)->set_y(kNaN); },
                     "seeds[0].points[1]", "must be finite");
  ExpectInvalidAfter(v1::JOB_TYPE_MEASURE, [](auto& q) { q.mutable_seeds(1)->mutable_points(0)->set_z(kInf); },
                     "seeds[1].points[0]", "must be finite");
  ExpectInvalidAfter(v1::JOB_TYPE_FIT_PIPES, [](auto& q) { q.mutable_seeds(0)->set_role(static_cast<v1::SeedRole>(9)); },
                     "seeds[0].role", "unknown value 9");
}

TEST(ValidateJobParams, MeasureNeedsOneGroundAndOneComponentSeed) {
  const auto type = v1::JOB_TYPE_MEASURE;
  ExpectInvalidAfter(type, [](auto& q) { q.clear_seeds(); }, "seeds", "exactly one GROUND and one COMPONENT");
  ExpectInvalidAfter(type, [](auto& q) { q.mutable_seeds()->RemoveLast(); }, "seeds", "got 1 groups");
  ExpectInvalidAfter(type, [](auto& q) { AddSeed(q, v1::SEED_ROLE_COMPONENT, "c2", 1); }, "seeds", "got 3 groups");
  ExpectInvalidAfter(type, [](auto& q) { q.mutable_seeds(1)->set_role(v1::SEED_ROLE_GROUND); },
                     "seeds", "got 2 GROUND and 0 COMPONENT");
  ExpectInvalidAfter(type, [](auto& q) { q.mutable_seeds(0)->set_role(v1::SEED_ROLE_OBJECT); },
                     "seeds[0].role", "GROUND and COMPONENT seed groups only");
  ExpectInvalidAfter(type, [](auto& q) { *q.mutable_seeds(0)->add_points() = Point(1, 2, 3); },
                     "seeds[0].points", "a GROUND seed is exactly one point, got 2");
  ExpectInvalidAfter(type, [](auto& q) { q.mutable_seeds(1)->clear_points(); },
                     "seeds[1].points", "a COMPONENT seed is exactly one point, got 0");
  // The order of the two groups does not matter.
  v1::SubmitJobRequest r = Valid(type);
  r.mutable_seeds()->SwapElements(0, 1);
  ExpectValid(r);
}

TEST(ValidateJobParams, SegmentTakesNoSeedsOrTheDualSeeds) {
  v1::SubmitJobRequest r = Valid(v1::JOB_TYPE_SEGMENT);
  ExpectValid(r);
  AddSeed(r, v1::SEED_ROLE_GROUND, "", 1);
  ExpectInvalid(r, "seeds", "(or none), got 1 groups");
  AddSeed(r, v1::SEED_ROLE_COMPONENT, "", 1);
  ExpectValid(r);
}

TEST(ValidateJobParams, FitPipesSeedsAreObjectsWithUniqueIdsAndPicks) {
  const auto type = v1::JOB_TYPE_FIT_PIPES;
  ExpectValid([] {
    v1::SubmitJobRequest r = Valid(v1::JOB_TYPE_FIT_PIPES);
    r.clear_seeds();  // automatic mode
    return r;
  }());
  ExpectInvalidAfter(type, [](auto& q) { AddSeed(q, v1::SEED_ROLE_OBJECT, "P7", 1); },
                     "seeds[1].object_id", "\"P7\" is used by an earlier group");
  ExpectInvalidAfter(type, [](auto& q) { q.mutable_seeds(0)->set_object_id(""); }, "seeds[0].object_id", "required");
  ExpectInvalidAfter(type, [](auto& q) { q.mutable_seeds(0)->clear_points(); }, "seeds[0].points", "got 0");
  ExpectInvalidAfter(type, [](auto& q) { AddSeed(q, v1::SEED_ROLE_OBJECT, "P8", 101); }, "seeds[1].points", "got 101");
  ExpectInvalidAfter(type, [](auto& q) { q.mutable_seeds(0)->set_role(v1::SEED_ROLE_GROUND); },
                     "seeds[0].role", "OBJECT seed groups only");
  ExpectInvalidAfter(type, [](auto& q) {
    for (int i = 0; i < 10'001; ++i) AddSeed(q, v1::SEED_ROLE_OBJECT, std::to_string(i), 1);
  }, "seeds", "at most 10000 groups");
}

TEST(ValidateJobParams, Preprocess) {
  const auto type = v1::JOB_TYPE_PREPROCESS;
  auto pre = [](v1::SubmitJobRequest& q) { return q.mutable_params()->mutable_preprocess(); };
  ExpectInvalidAfter(type, [&](auto& q) { pre(q)->set_voxel_size(-1); },
                     "params.preprocess.voxel_size", "must be >= 0 (m), got -1");
  ExpectInvalidAfter(type, [&](auto& q) { pre(q)->set_voxel_size(kNaN); }, "params.preprocess.voxel_size", "finite");
  ExpectInvalidAfter(type, [&](auto& q) { pre(q)->set_voxel_size(20'000); },
                     "params.preprocess.voxel_size", "must be <= 10000 (m)");
  ExpectInvalidAfter(type, [&](auto& q) { pre(q)->set_duplicate_tolerance(0.001); },
                     "params.preprocess.duplicate_tolerance", "remove_duplicates is false");
  ExpectInvalidAfter(type, [&](auto& q) {
    pre(q)->set_remove_duplicates(true);
    pre(q)->set_duplicate_tolerance(-0.001);
  }, "params.preprocess.duplicate_tolerance", "must be >= 0");
  ExpectInvalidAfter(type, [&](auto& q) {
    pre(q)->set_remove_outliers(true);
    pre(q)->mutable_outliers()->set_k(1001);
  }, "params.preprocess.outliers.k", "1..1000");
  ExpectInvalidAfter(type, [&](auto& q) {
    pre(q)->set_remove_outliers(true);
    pre(q)->mutable_outliers()->set_std_ratio(-2);
  }, "params.preprocess.outliers.std_ratio", "must be > 0");
  ExpectInvalidAfter(type, [&](auto& q) { pre(q)->mutable_outliers()->set_k(20); },
                     "params.preprocess.outliers", "remove_outliers is false");
  ExpectInvalidAfter(type, [&](auto& q) {
    pre(q)->mutable_normals()->set_mode(v1::NORMALS_MODE_KNN);
    pre(q)->mutable_normals()->set_k(2);
  }, "params.preprocess.normals.k", "3..1000");
  ExpectInvalidAfter(type, [&](auto& q) { pre(q)->mutable_normals()->set_k(30); },
                     "params.preprocess.normals.k", "only with mode KNN");
  ExpectInvalidAfter(type, [&](auto& q) { pre(q)->mutable_normals()->set_mode(v1::NORMALS_MODE_RADIUS); },
                     "params.preprocess.normals.radius", "required");
  ExpectInvalidAfter(type, [&](auto& q) {
    pre(q)->mutable_normals()->set_mode(v1::NORMALS_MODE_AUTO);
    pre(q)->mutable_normals()->set_radius(0.05);
  }, "params.preprocess.normals.radius", "only with mode RADIUS");
  ExpectInvalidAfter(type, [&](auto& q) {
    pre(q)->mutable_normals()->set_mode(v1::NORMALS_MODE_AUTO);
    pre(q)->mutable_normals()->mutable_viewpoint()->set_x(kNaN);
  }, "params.preprocess.normals.viewpoint", "finite");
  ExpectInvalidAfter(type, [&](auto& q) { pre(q)->set_output_format(static_cast<v1::CloudFormat>(7)); },
                     "params.preprocess.output_format", "unknown value");
  ExpectInvalidAfter(type, [&](auto& q) { q.clear_params(); }, "params.preprocess", "no step enabled");

  v1::SubmitJobRequest r = Valid(type);
  v1::PreprocessParams* p = pre(r);
  p->set_remove_duplicates(true);
  p->set_remove_outliers(true);
  p->mutable_outliers()->set_k(20);
  p->mutable_outliers()->set_std_ratio(2.0);
  p->mutable_normals()->set_mode(v1::NORMALS_MODE_RADIUS);
  p->mutable_normals()->set_radius(0.05);
  *p->mutable_normals()->mutable_viewpoint() = Point(500010, 4000020, 1.6);
  p->set_output_format(v1::CLOUD_FORMAT_LAS);
  ExpectValid(r);
}

TEST(ValidateJobParams, Reconstruct) {
  const auto type = v1::JOB_TYPE_RECONSTRUCT;
  auto rec = [](v1::SubmitJobRequest& q) { return q.mutable_params()->mutable_reconstruct(); };
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->set_matcher(static_cast<v1::MatcherType>(-3)); },
                     "params.reconstruct.matcher", "unknown value -3");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->set_exhaustive_max_images(1); },
                     "params.reconstruct.exhaustive_max_images", "2..100000");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->set_max_image_size(32); },
                     "params.reconstruct.max_image_size", "64..16384 (px; 0 = default), got 32");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->set_max_features(10); }, "params.reconstruct.max_features", "100..");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->set_spatial_max_distance(-5); },
                     "params.reconstruct.spatial_max_distance", ">= 0");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->mutable_gps()->set_horizontal_sigma(-0.02); },
                     "params.reconstruct.gps.horizontal_sigma", ">= 0");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->mutable_gps()->set_vertical_sigma(5000); },
                     "params.reconstruct.gps.vertical_sigma", "<= 1000");
  ExpectInvalidAfter(type, [&](auto& q) {
    rec(q)->set_matcher(v1::MATCHER_TYPE_SPATIAL);
    rec(q)->mutable_gps()->set_ignore_gps(true);
  }, "params.reconstruct.matcher", "SPATIAL matching needs GPS");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->mutable_dense()->set_min_ncc(1.0); },
                     "params.reconstruct.dense.min_ncc", "must be < 1");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->mutable_dense()->set_min_ncc(-1.0); },
                     "params.reconstruct.dense.min_ncc", "must be > -1");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->mutable_dense()->set_window_radius(100); },
                     "params.reconstruct.dense.window_radius", "1..32");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->mutable_dense()->set_max_depth_error(1.5); },
                     "params.reconstruct.dense.max_depth_error", "< 1");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->mutable_dense()->set_max_reprojection_error(kInf); },
                     "params.reconstruct.dense.max_reprojection_error", "finite");
  ExpectInvalidAfter(type, [&](auto& q) { rec(q)->mutable_dense()->set_method(static_cast<v1::DenseMethod>(8)); },
                     "params.reconstruct.dense.method", "unknown value");

  v1::SubmitJobRequest r = Valid(type);
  v1::ReconstructParams* p = rec(r);
  p->set_matcher(v1::MATCHER_TYPE_SPATIAL);
  p->set_spatial_max_neighbors(30);
  p->set_camera_model(v1::CAMERA_MODEL_OPENCV);
  p->mutable_gps()->set_horizontal_sigma(0.02);
  p->mutable_dense()->set_method(v1::DENSE_METHOD_CPU);
  p->mutable_dense()->set_min_ncc(-0.2);
  p->mutable_dense()->set_max_depth_error(0.01);
  ExpectValid(r);
}

TEST(ValidateJobParams, Segment) {
  const auto type = v1::JOB_TYPE_SEGMENT;
  auto seg = [](v1::SubmitJobRequest& q) { return q.mutable_params()->mutable_segment(); };
  ExpectInvalidAfter(type, [&](auto& q) { seg(q)->mutable_region_growing()->set_k(1); },
                     "params.segment.region_growing.k", "3..1000");
  ExpectInvalidAfter(type, [&](auto& q) { seg(q)->mutable_region_growing()->set_smoothness_deg(90); },
                     "params.segment.region_growing.smoothness_deg", "must be < 90 (deg; 0 = default), got 90");
  ExpectInvalidAfter(type, [&](auto& q) { seg(q)->mutable_region_growing()->set_curvature_threshold(0.5); },
                     "params.segment.region_growing.curvature_threshold", "<= 0.333333");
  ExpectInvalidAfter(type, [&](auto& q) { seg(q)->mutable_dbscan()->set_eps(-0.1); },
                     "params.segment.dbscan.eps", ">= 0 (m)");
  ExpectInvalidAfter(type, [&](auto& q) { seg(q)->mutable_dbscan()->set_min_points(20'000); },
                     "params.segment.dbscan.min_points", "1..10000");
  ExpectInvalidAfter(type, [&](auto& q) { seg(q)->mutable_dbscan()->set_min_cluster_size(~uint64_t{0}); },
                     "params.segment.dbscan.min_cluster_size", "1..10000000000");
  ExpectInvalidAfter(type, [&](auto& q) { seg(q)->mutable_ground()->set_band(-0.05); },
                     "params.segment.ground.band", ">= 0");
  ExpectInvalidAfter(type, [&](auto& q) { seg(q)->mutable_component()->set_eps(kNaN); },
                     "params.segment.component.eps", "finite");
  ExpectInvalidAfter(type, [&](auto& q) { seg(q)->set_method(static_cast<v1::SegmentMethod>(5)); },
                     "params.segment.method", "unknown value");

  v1::SubmitJobRequest r = Valid(type);
  seg(r)->set_method(v1::SEGMENT_METHOD_DBSCAN);
  seg(r)->mutable_dbscan()->set_eps(0.025);
  seg(r)->mutable_dbscan()->set_min_points(20);
  seg(r)->mutable_region_growing()->set_curvature_threshold(1.0 / 3.0);
  ExpectValid(r);
}

TEST(ValidateJobParams, FitPipes) {
  const auto type = v1::JOB_TYPE_FIT_PIPES;
  auto fit = [](v1::SubmitJobRequest& q) { return q.mutable_params()->mutable_fit_pipes(); };
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->set_band_width(-0.01); }, "params.fit_pipes.band_width", ">= 0 (m)");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->set_neighborhood_radius(kNaN); },
                     "params.fit_pipes.neighborhood_radius", "finite");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->set_max_axis_iterations(-1); },
                     "params.fit_pipes.max_axis_iterations", "1..1000");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->set_axis_convergence_deg(11); },
                     "params.fit_pipes.axis_convergence_deg", "<= 10");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->set_snap_tolerance(-0.001); },
                     "params.fit_pipes.snap_tolerance", "> 0");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->set_snap_tolerance(2); }, "params.fit_pipes.snap_tolerance", "<= 1");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->set_gap_threshold(-1); }, "params.fit_pipes.gap_threshold", ">= 0");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->set_site_catalog_only(true); },
                     "params.fit_pipes.site_catalog_only", "no site_catalog");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->mutable_site_catalog(); },
                     "params.fit_pipes.site_catalog", "must name a dataset_id or an artifact");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->add_standards(""); }, "params.fit_pipes.standards[0]", "required");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->mutable_automatic()->set_min_radius(0.7); },
                     "params.fit_pipes.automatic.min_radius", "must be < max_radius (0.65 m, the default)");
  ExpectInvalidAfter(type, [&](auto& q) {
    fit(q)->mutable_automatic()->set_min_radius(0.2);
    fit(q)->mutable_automatic()->set_max_radius(0.1);
  }, "params.fit_pipes.automatic.min_radius", "must be < max_radius (0.1 m)");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->mutable_automatic()->set_max_radius(0.004); },
                     "params.fit_pipes.automatic.min_radius", "must be < max_radius (0.004 m)");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->mutable_automatic()->set_min_support(5); },
                     "params.fit_pipes.automatic.min_support", "10..");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->mutable_automatic()->set_merge_angle_deg(60); },
                     "params.fit_pipes.automatic.merge_angle_deg", "<= 45");
  ExpectInvalidAfter(type, [&](auto& q) { fit(q)->mutable_automatic()->set_normal_threshold_deg(-10); },
                     "params.fit_pipes.automatic.normal_threshold_deg", "> 0");

  v1::SubmitJobRequest r = Valid(type);
  v1::FitPipesParams* p = fit(r);
  p->mutable_site_catalog()->mutable_artifact()->set_job_id("job_1");
  p->mutable_site_catalog()->mutable_artifact()->set_artifact_name("catalog.csv");
  p->set_site_catalog_only(true);
  p->add_standards("ASME B36.10M");
  p->set_snap_tolerance(0.003);
  p->mutable_automatic()->set_max_radius(0.3);
  ExpectValid(r);
}

TEST(ValidateJobParams, Measure) {
  const auto type = v1::JOB_TYPE_MEASURE;
  auto mea = [](v1::SubmitJobRequest& q) { return q.mutable_params()->mutable_measure(); };
  ExpectInvalidAfter(type, [&](auto& q) { mea(q)->mutable_ground()->set_seed_radius(-1); },
                     "params.measure.ground.seed_radius", ">= 0 (m)");
  ExpectInvalidAfter(type, [&](auto& q) { mea(q)->mutable_ground()->set_ransac_threshold(kNaN); },
                     "params.measure.ground.ransac_threshold", "finite");
  ExpectInvalidAfter(type, [&](auto& q) { mea(q)->mutable_component()->set_eps(500); },
                     "params.measure.component.eps", "<= 100");
  ExpectInvalidAfter(type, [&](auto& q) { mea(q)->mutable_planes()->set_k(5000); }, "params.measure.planes.k", "3..1000");
  ExpectInvalidAfter(type, [&](auto& q) { mea(q)->mutable_planes()->set_smoothness_deg(-1.8); },
                     "params.measure.planes.smoothness_deg", "> 0");
  ExpectInvalidAfter(type, [&](auto& q) { mea(q)->mutable_normals()->set_mode(v1::NORMALS_MODE_RADIUS); },
                     "params.measure.normals.radius", "required");
  ExpectInvalidAfter(type, [&](auto& q) { mea(q)->set_plane_distance_threshold(-0.01); },
                     "params.measure.plane_distance_threshold", ">= 0");
  ExpectInvalidAfter(type, [&](auto& q) { mea(q)->set_coplanar_angle_deg(50); }, "params.measure.coplanar_angle_deg",
                     "<= 45");
  ExpectInvalidAfter(type, [&](auto& q) { mea(q)->set_parallel_tolerance_deg(kInf); },
                     "params.measure.parallel_tolerance_deg", "finite");
  ExpectInvalidAfter(type, [&](auto& q) { mea(q)->set_adjacency_distance(-0.03); },
                     "params.measure.adjacency_distance", ">= 0");
  ExpectInvalidAfter(type, [&](auto& q) { mea(q)->mutable_design()->set_dataset_id("a b"); },
                     "params.measure.design.dataset_id", "only letters");

  auto with_design = [&](v1::SubmitJobRequest& q) {
    mea(q)->mutable_design()->set_dataset_id("ds_design");
    v1::ToleranceRule* rule = mea(q)->mutable_tolerances()->add_rules();
    rule->set_kind(v1::DIMENSION_KIND_EDGE_LENGTH);
    rule->set_up_to(3.0);
    rule->set_plus(0.006);
    rule->set_minus(0.006);
    return mea(q)->mutable_tolerances()->mutable_rules(0);
  };
  ExpectInvalidAfter(type, [&](auto& q) {
    with_design(q);
    mea(q)->clear_design();
  }, "params.measure.tolerances", "no design to compare with");
  ExpectInvalidAfter(type, [&](auto& q) { with_design(q)->set_kind(v1::DIMENSION_KIND_UNSPECIFIED); },
                     "params.measure.tolerances.rules[0].kind", "required");
  ExpectInvalidAfter(type, [&](auto& q) { with_design(q)->set_plus(-0.006); },
                     "params.measure.tolerances.rules[0].plus", ">= 0 (m)");
  ExpectInvalidAfter(type, [&](auto& q) {
    with_design(q)->set_plus(0);
    mea(q)->mutable_tolerances()->mutable_rules(0)->set_minus(0);
  }, "params.measure.tolerances.rules[0]", "both 0");
  ExpectInvalidAfter(type, [&](auto& q) {
    v1::ToleranceRule* rule = with_design(q);
    rule->set_kind(v1::DIMENSION_KIND_ANGLE);
    rule->set_up_to(200);
  }, "params.measure.tolerances.rules[0].up_to", "<= 180 (deg");

  v1::SubmitJobRequest r = Valid(type);
  with_design(r);
  mea(r)->mutable_tolerances()->set_standard("PCI MNL-135");
  mea(r)->mutable_component()->set_min_cluster_size(10'000);
  ExpectValid(r);
}

TEST(ValidateJobParams, BimUpdate) {
  const auto type = v1::JOB_TYPE_BIM_UPDATE;
  auto bim = [](v1::SubmitJobRequest& q) { return q.mutable_params()->mutable_bim_update(); };
  ExpectInvalidAfter(type, [&](auto& q) { q.clear_params(); }, "params.bim_update.design", "required");
  ExpectInvalidAfter(type, [&](auto& q) { bim(q)->mutable_design()->clear_dataset_id(); },
                     "params.bim_update.design", "must name a dataset_id or an artifact");
  ExpectInvalidAfter(type, [&](auto& q) { bim(q)->set_voxel_size(-0.01); }, "params.bim_update.voxel_size", ">= 0 (m)");
  ExpectInvalidAfter(type, [&](auto& q) { bim(q)->mutable_outliers()->set_k(-20); },
                     "params.bim_update.outliers.k", "1..1000");
  ExpectInvalidAfter(type, [&](auto& q) {
    bim(q)->mutable_outliers()->set_k(20);
    bim(q)->set_skip_outlier_removal(true);
  }, "params.bim_update.outliers", "skip_outlier_removal is true");
  ExpectInvalidAfter(type, [&](auto& q) { bim(q)->mutable_registration()->set_feature_radius(kNaN); },
                     "params.bim_update.registration.feature_radius", "finite");
  ExpectInvalidAfter(type, [&](auto& q) { bim(q)->mutable_registration()->set_icp_max_iterations(20'000); },
                     "params.bim_update.registration.icp_max_iterations", "1..10000");
  ExpectInvalidAfter(type, [&](auto& q) { bim(q)->mutable_registration()->set_icp_relative_rmse(1); },
                     "params.bim_update.registration.icp_relative_rmse", "< 1");
  ExpectInvalidAfter(type, [&](auto& q) { bim(q)->mutable_registration()->set_mode(static_cast<v1::RegistrationMode>(4)); },
                     "params.bim_update.registration.mode", "unknown value 4");
  ExpectInvalidAfter(type, [&](auto& q) { bim(q)->mutable_instances()->set_eps(-0.025); },
                     "params.bim_update.instances.eps", ">= 0");
  ExpectInvalidAfter(type, [&](auto& q) { bim(q)->set_size_tolerance(1.5); }, "params.bim_update.size_tolerance",
                     "<= 1");
  ExpectInvalidAfter(type, [&](auto& q) { bim(q)->set_match_max_distance(-0.5); },
                     "params.bim_update.match_max_distance", ">= 0");

  v1::SubmitJobRequest r = Valid(type);
  v1::BimUpdateParams* p = bim(r);
  p->set_voxel_size(0.01);
  p->mutable_outliers()->set_k(20);
  p->mutable_outliers()->set_std_ratio(2);
  p->mutable_registration()->set_mode(v1::REGISTRATION_MODE_RANSAC_ICP);
  p->mutable_registration()->set_global_iterations(100'000);
  p->mutable_instances()->set_eps(0.025);
  p->mutable_instances()->set_min_points(20);
  ExpectValid(r);
}

}  // namespace
}  // namespace asbuilt::api
