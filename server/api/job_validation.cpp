#include "server/api/job_validation.h"

#include <cmath>
#include <set>
#include <string>

#include "asbuilt/v1/jobs.pb.h"
#include "server/api/field_checks.h"
#include "server/api/job_type_names.h"
#include "server/api/job_params_checks.h"

namespace asbuilt::api {
namespace {

constexpr int kMaxSeedGroups = 10'000;
constexpr int kMaxPicksPerObject = 100;

Error Invalid(const std::string& path, const std::string& rule) {
  return MakeError(ErrorCode::kInvalidArgument, path + ": " + rule);
}

std::string TypeName(v1::JobType type) { return JobTypeName(type); }

// The params oneof case each job type takes.
v1::JobParams::ParamsCase ParamsCaseOf(v1::JobType type) {
  switch (type) {
    case v1::JOB_TYPE_RECONSTRUCT: return v1::JobParams::kReconstruct;
    case v1::JOB_TYPE_PREPROCESS: return v1::JobParams::kPreprocess;
    case v1::JOB_TYPE_SEGMENT: return v1::JobParams::kSegment;
    case v1::JOB_TYPE_FIT_PIPES: return v1::JobParams::kFitPipes;
    case v1::JOB_TYPE_MEASURE: return v1::JobParams::kMeasure;
    case v1::JOB_TYPE_BIM_UPDATE: return v1::JobParams::kBimUpdate;
    default: return v1::JobParams::PARAMS_NOT_SET;
  }
}

Status CheckType(const v1::SubmitJobRequest& request) {
  ASBUILT_RETURN_IF_ERROR(CheckEnum("type", request.type(), v1::JobType_IsValid));
  if (request.type() == v1::JOB_TYPE_UNSPECIFIED) {
    return Invalid("type", "required (reconstruct, preprocess, segment, fit_pipes, measure or bim_update)");
  }
  const v1::JobParams::ParamsCase given = request.params().params_case();
  if (given != v1::JobParams::PARAMS_NOT_SET && given != ParamsCaseOf(request.type())) {
    const std::string field = v1::JobParams::descriptor()->FindFieldByNumber(given)->name();
    return Invalid("params", "holds " + field + " parameters, but type is " + TypeName(request.type()));
  }
  return Status::Ok();
}

// Every job type reads exactly one primary input today (see JobType).
Status CheckInputs(const v1::SubmitJobRequest& request) {
  const char* what = request.type() == v1::JOB_TYPE_RECONSTRUCT ? "an IMAGE_SET" : "a POINT_CLOUD";
  if (request.inputs_size() != 1) {
    return Invalid("inputs", TypeName(request.type()) + " takes exactly one input (" + what + "), got " +
                                 std::to_string(request.inputs_size()));
  }
  return CheckJobInput("inputs[0]", request.inputs(0));
}

Status CheckSeedGroup(const std::string& path, const v1::SeedGroup& group) {
  ASBUILT_RETURN_IF_ERROR(CheckEnum(path + ".role", group.role(), v1::SeedRole_IsValid));
  for (int i = 0; i < group.points_size(); ++i) {
    const v1::Vec3d& p = group.points(i);
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) {
      return Invalid(path + ".points[" + std::to_string(i) + "]", "must be finite (x, y, z)");
    }
  }
  return Status::Ok();
}

// fit_pipes: any number of OBJECT groups (none = automatic mode), unique ids.
Status CheckObjectSeeds(const v1::SubmitJobRequest& request) {
  std::set<std::string> ids;
  for (int i = 0; i < request.seeds_size(); ++i) {
    const v1::SeedGroup& group = request.seeds(i);
    const std::string path = "seeds[" + std::to_string(i) + "]";
    if (group.role() != v1::SEED_ROLE_OBJECT) {
      return Invalid(path + ".role", TypeName(request.type()) + " takes OBJECT seed groups only");
    }
    ASBUILT_RETURN_IF_ERROR(CheckText(path + ".object_id", group.object_id(), 64, true));
    if (!ids.insert(group.object_id()).second) {
      return Invalid(path + ".object_id", "\"" + group.object_id() + "\" is used by an earlier group");
    }
    if (group.points_size() < 1 || group.points_size() > kMaxPicksPerObject) {
      return Invalid(path + ".points", "an object takes 1.." + std::to_string(kMaxPicksPerObject) +
                                           " picks, got " + std::to_string(group.points_size()));
    }
  }
  return Status::Ok();
}

// measure (required) and segment (optional): one GROUND and one COMPONENT
// group of one point each.
Status CheckDualSeeds(const v1::SubmitJobRequest& request, bool required) {
  if (request.seeds_size() == 0 && !required) return Status::Ok();
  const std::string type = TypeName(request.type());
  if (request.seeds_size() != 2) {
    return Invalid("seeds", type + " needs exactly one GROUND and one COMPONENT seed group" +
                                (required ? "" : " (or none)") + ", got " +
                                std::to_string(request.seeds_size()) + " groups");
  }
  int ground = 0;
  int component = 0;
  for (int i = 0; i < request.seeds_size(); ++i) {
    const v1::SeedGroup& group = request.seeds(i);
    const std::string path = "seeds[" + std::to_string(i) + "]";
    if (group.role() == v1::SEED_ROLE_GROUND) ++ground;
    else if (group.role() == v1::SEED_ROLE_COMPONENT) ++component;
    else return Invalid(path + ".role", type + " takes GROUND and COMPONENT seed groups only");
    if (group.points_size() != 1) {
      const char* role = group.role() == v1::SEED_ROLE_GROUND ? "GROUND" : "COMPONENT";
      return Invalid(path + ".points", std::string("a ") + role + " seed is exactly one point, got " +
                                           std::to_string(group.points_size()));
    }
  }
  if (ground != 1 || component != 1) {
    return Invalid("seeds", type + " needs one GROUND and one COMPONENT seed group, got " + std::to_string(ground) +
                                " GROUND and " + std::to_string(component) + " COMPONENT");
  }
  return Status::Ok();
}

Status CheckSeeds(const v1::SubmitJobRequest& request) {
  if (request.seeds_size() > kMaxSeedGroups) {
    return Invalid("seeds", "at most " + std::to_string(kMaxSeedGroups) + " groups, got " +
                                std::to_string(request.seeds_size()));
  }
  for (int i = 0; i < request.seeds_size(); ++i) {
    ASBUILT_RETURN_IF_ERROR(CheckSeedGroup("seeds[" + std::to_string(i) + "]", request.seeds(i)));
  }
  switch (request.type()) {
    case v1::JOB_TYPE_FIT_PIPES: return CheckObjectSeeds(request);
    case v1::JOB_TYPE_MEASURE: return CheckDualSeeds(request, true);
    case v1::JOB_TYPE_SEGMENT: return CheckDualSeeds(request, false);
    default: break;
  }
  if (request.seeds_size() != 0) {
    return Invalid("seeds", TypeName(request.type()) + " takes no seeds, got " +
                                std::to_string(request.seeds_size()) + " groups");
  }
  return Status::Ok();
}

// Absent params are the type's defaults, checked like given ones (a
// bim_update without params lacks its required design).
Status CheckParams(const v1::SubmitJobRequest& request) {
  const v1::JobParams& params = request.params();
  switch (request.type()) {
    case v1::JOB_TYPE_RECONSTRUCT: return CheckReconstructParams("params.reconstruct", params.reconstruct());
    case v1::JOB_TYPE_PREPROCESS: return CheckPreprocessParams("params.preprocess", params.preprocess());
    case v1::JOB_TYPE_SEGMENT: return CheckSegmentParams("params.segment", params.segment());
    case v1::JOB_TYPE_FIT_PIPES: return CheckFitPipesParams("params.fit_pipes", params.fit_pipes());
    case v1::JOB_TYPE_MEASURE: return CheckMeasureParams("params.measure", params.measure());
    case v1::JOB_TYPE_BIM_UPDATE: return CheckBimUpdateParams("params.bim_update", params.bim_update());
    default: break;
  }
  return MakeError(ErrorCode::kInternal, "CheckParams: job type " + std::to_string(request.type()) +
                                             " passed CheckType but has no parameter check");
}

}  // namespace

Status ValidateJobParams(const v1::SubmitJobRequest& request) {
  ASBUILT_RETURN_IF_ERROR(CheckType(request));
  ASBUILT_RETURN_IF_ERROR(CheckInt("priority", request.priority(), -100, 100, "higher runs first", ZeroIs::kValue));
  ASBUILT_RETURN_IF_ERROR(CheckText("name", request.name(), 255, false));
  ASBUILT_RETURN_IF_ERROR(CheckInputs(request));
  ASBUILT_RETURN_IF_ERROR(CheckSeeds(request));
  return CheckParams(request);
}

}  // namespace asbuilt::api
