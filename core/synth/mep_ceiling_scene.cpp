#include "core/synth/mep_ceiling_scene.h"

#include <cmath>
#include <string>
#include <vector>

#include "core/bim/ifc4_mep_design_writer.h"
#include "core/synth/mep_as_built.h"
#include "core/synth/mep_design_layout.h"
#include "core/synth/mep_scan.h"
#include "core/synth/mep_scene_builder.h"

namespace asbuilt::synth {

namespace {

using Eigen::Vector3d;

constexpr int kLayoutAttempts = 8;

Status Check(bool ok, const char* what) {
  if (ok) return Status::Ok();
  return MakeError(ErrorCode::kInvalidArgument, std::string("mep ceiling: ") + what);
}

bool In(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

Status Validate(const MepCeilingOptions& o) {
  for (const Status& s : {
           Check(o.origin.allFinite(), "origin must be finite"),
           Check(In(o.width_m, 6, 200), "width_m must be in [6, 200]"),
           Check(In(o.depth_m, 6, 200), "depth_m must be in [6, 200]"),
           Check(In(o.storey_height_m, 2.5, 10), "storey_height_m must be in [2.5, 10]"),
           Check(o.components >= 10 && o.components <= 400, "components must be in [10, 400]"),
           Check(In(o.min_shift_m, 0, 1) && In(o.max_shift_m, 0, 1) && o.min_shift_m <= o.max_shift_m,
                 "min_shift_m and max_shift_m must satisfy 0 <= min_shift_m <= max_shift_m <= 1"),
           Check(o.stations >= 1 && o.stations <= 100, "stations must be in [1, 100]"),
           Check(In(o.noise_m, 0, 0.05), "noise_m must be in [0, 0.05]"),
           Check(o.target_points >= 10'000 && o.target_points <= 100'000'000, "target_points must be in [1e4, 1e8]"),
           Check(In(o.outlier_fraction, 0, 0.5), "outlier_fraction must be in [0, 0.5]"),
           Check(In(o.scan_yaw_deg, -360, 360), "scan_yaw_deg must be in [-360, 360]"),
           Check(o.scan_offset.allFinite() && o.scan_offset.norm() <= 1000, "scan_offset must be finite, within 1 km"),
       }) {
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

struct Planned {
  MepLayout layout;
  MepAsBuilt as_built;
};

// A layout where every requested deviation finds its place (a small floor
// may need a few tries).
Result<Planned> Plan(const MepCeilingOptions& o, uint64_t seed) {
  Error last = MakeError(ErrorCode::kInternal, "mep ceiling: no layout");
  for (int attempt = 0; attempt < kLayoutAttempts; ++attempt) {
    MepLayout layout = PlanMepLayout(o, DeriveSeed(seed, 0x6c61796fULL, static_cast<uint64_t>(attempt)));
    if (layout.design.components.size() < 6) {
      last = MakeError(ErrorCode::kInvalidArgument, "mep ceiling: the floor has no room for MEP runs (width_m, depth_m, "
                                                    "storey_height_m or max_shift_m)");
      continue;
    }
    Rng rng(DeriveSeed(seed, 0x64657669ULL, static_cast<uint64_t>(attempt)));
    auto as_built = ApplyMepDeviations(layout, o, rng);
    if (!as_built) {
      // The floor is too small for what was asked: the caller's to change.
      last = MakeError(ErrorCode::kInvalidArgument, as_built.error().message +
                                                        " (a larger width_m / depth_m, more components, or reroute / "
                                                        "missing / extra off)");
      continue;
    }
    return Planned{std::move(layout), std::move(as_built).value()};
  }
  return last;
}

// The design in global coordinates, with the design hangers as kOther
// structure (the IFC's IfcBuildingElementProxy 'hanger').
bim::DesignModel GlobalDesign(const MepLayout& layout, const Vector3d& origin) {
  bim::DesignModel design = layout.design;
  for (const MepHanger& h : layout.hangers) {
    for (auto& box : HangerBoxes(layout, layout.design.components[static_cast<size_t>(h.component)], h.along)) {
      design.structure.push_back(box);
    }
  }
  for (auto& c : design.components) TranslateComponent(c, origin);
  for (auto& s : design.structure) s.centre += origin;
  return design;
}

std::vector<MepTruthComponent> Truth(const MepAsBuilt& as_built, const bim::DesignModel& design,
                                     const MepSceneIds& ids, const Vector3d& origin) {
  std::vector<MepTruthComponent> truth;
  for (size_t i = 0; i < as_built.components.size(); ++i) {
    const MepAsBuiltComponent& c = as_built.components[i];
    MepTruthComponent t;
    t.as_built = c.geometry;
    TranslateComponent(t.as_built, origin);
    t.kind = c.geometry.kind;
    t.fitting = c.geometry.fitting;
    t.status = c.status;
    t.section = c.geometry.section;
    t.as_built_start = t.as_built.start;
    t.as_built_end = t.as_built.end;
    t.object_id = ids.component_object[i];
    if (c.design_index >= 0) {
      const bim::DesignComponent& d = design.components[static_cast<size_t>(c.design_index)];
      t.guid = d.guid;
      t.as_built.guid = d.guid;
      t.as_built.step_id = d.step_id;
      t.design_start = d.start;
      t.design_end = d.end;
    } else {
      t.design_start = t.design_end = Vector3d::Constant(std::nan(""));
    }
    truth.push_back(std::move(t));
  }
  return truth;
}

}  // namespace

Result<MepCeilingScene> BuildMepCeilingScene(const MepCeilingOptions& options, uint64_t seed,
                                             const Progress& progress) {
  if (Status s = Validate(options); !s.ok()) return s.error();
  if (!progress.Update("mep layout", 0.0)) return MakeError(ErrorCode::kCancelled, "mep ceiling: cancelled");
  auto planned = Plan(options, seed);
  if (!planned) return planned.error();
  const MepLayout& layout = planned->layout;

  MepCeilingScene out;
  bim::IfcMepDesignInfo info;
  info.project.project_name = "AsBuilt MEP ceiling";
  info.project.building_name = "Generated building";
  info.project.storey_name = "Level 1";
  info.project.origin = options.origin;
  info.project.guid_key = "asbuilt-mep-ceiling/" + std::to_string(seed);
  info.project.file_name = "design.ifc";
  info.nominal_size = layout.nominal;
  info.nominal_diameter_m = layout.nominal_diameter_m;
  auto text = bim::WriteIfc4MepDesign(GlobalDesign(layout, options.origin), info, &out.design);
  if (!text) return MakeError(ErrorCode::kInternal, "mep ceiling: design IFC: " + text.error().message);
  out.design_ifc = std::move(text).value();
  // The hangers are in the file (IfcBuildingElementProxy 'hanger') but not
  // structure a design reader returns: walls, columns, beams and slabs are.
  std::erase_if(out.design.structure,
                [](const bim::StructuralElement& e) { return e.kind == bim::StructureKind::kOther; });
  if (!progress.Update("mep layout", 1.0)) return MakeError(ErrorCode::kCancelled, "mep ceiling: cancelled");

  MepSceneIds ids;
  auto scene = BuildMepScene(layout, planned->as_built, options.origin, seed, ids);
  if (!scene) return scene.error();
  auto scan = ScanMepScene(*scene, layout, ids, options, seed, progress.Sub(0.05, 1.0));
  if (!scan) return scan.error();
  out.truth = Truth(planned->as_built, out.design, ids, options.origin);
  out.scan = std::move(scan->cloud);
  out.point_class = std::move(scan->classes);
  out.scan_to_design = scan->scan_to_design;
  out.stations = std::move(scan->stations);
  out.scan_step_deg = scan->step_deg;
  return out;
}

}  // namespace asbuilt::synth
