// A small MEP ceiling for the bim_scan tests (test-only, header-only): a
// room (floor and ceiling slabs, a beam, two columns, a wall), a round pipe
// run (NPS 6 straight, an equal tee with a branch, a concentric reducer to
// NPS 4, a long-radius 90 deg elbow), a rectangular duct run (500 x 300 mm,
// a square-throat 90 deg elbow), hanger rods and a duct trapeze, scanned by
// ScanTls from two stations with 2 mm range noise (occlusion by the
// scanner's line of sight). The design is what was built, optionally with
// its MEP components shifted (the scan must win over the prior).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/bim/design_model.h"
#include "core/bim/scan_class.h"
#include "core/catalog/pipe_catalog.h"
#include "core/synth/cylinder_surface.h"
#include "core/synth/pipe_router.h"
#include "core/synth/prism_object.h"
#include "core/synth/scene.h"
#include "core/synth/tls_scanner.h"

namespace asbuilt::bim_scan::testing {

using Eigen::Vector3d;

struct TruthSegment {
  bim::DesignKind kind = bim::DesignKind::kPipeSegment;
  Vector3d start, end;  // global
  double radius = 0.0, width = 0.0, height = 0.0;
};

struct TruthFitting {
  bim::FittingKind kind = bim::FittingKind::kElbow;
  bool duct = false;
  Vector3d centre;            // global
  std::vector<int> segments;  // indices into truth segments
};

struct MepTestScan {
  PointCloud scan;                       // global = design frame
  std::vector<bim::ScanClass> truth;     // per point
  bim::DesignModel design;
  std::vector<TruthSegment> segments;
  std::vector<TruthFitting> fittings;
};

inline const Vector3d kTestOrigin(500000.0, 4000000.0, 100.0);

class MepTestSceneBuilder {
 public:
  explicit MepTestSceneBuilder(Vector3d design_shift) : shift_(design_shift), scene_("bim-scan-test", 7, kTestOrigin) {}

  Result<MepTestScan> Build(double step_deg, uint64_t seed) {
    AddStructure();
    if (Status s = AddPipeRun(); !s.ok()) return s.error();
    if (Status s = AddDuctRun(); !s.ok()) return s.error();
    AddHangers();
    scene_.Finalize();
    synth::TlsOptions tls;
    tls.stations = {Vector3d(3.0, 3.2, 1.4), Vector3d(7.0, 2.0, 1.4)};
    tls.horizontal_step_deg = step_deg;
    tls.vertical_step_deg = step_deg;
    tls.vertical_min_deg = -10.0;
    tls.range_noise_sigma_m = 0.002;
    tls.threads = 1;
    auto scan = synth::ScanTls(scene_, tls, seed);
    if (!scan.ok()) return scan.error();
    out_.scan = std::move(scan->cloud);
    out_.truth.reserve(out_.scan.size());
    for (const int32_t id : out_.scan.object_ids()) {
      const auto it = class_of_.find(id);
      out_.truth.push_back(it == class_of_.end() ? bim::ScanClass::kOther : it->second);
    }
    return std::move(out_);
  }

 private:
  Vector3d G(const Vector3d& local) const { return kTestOrigin + local; }

  void Box(synth::ObjectType type, const Vector3d& lo, const Vector3d& hi) {
    const Vector3d c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
    synth::PrismPlacement p;
    p.section = {{-h.y(), -h.z()}, {h.y(), -h.z()}, {h.y(), h.z()}, {-h.y(), h.z()}};
    p.base = Vector3d(lo.x(), c.y(), c.z());
    p.axis = Vector3d::UnitX();
    p.u_axis = Vector3d::UnitY();
    p.length = hi.x() - lo.x();
    auto id = synth::AddPrismObject(scene_, type, "structure", synth::StandardMaterial("concrete"), p);
    if (!id.ok()) return;
    class_of_[*id] = bim::ScanClass::kStructure;
    bim::StructuralElement e;
    e.kind = type == synth::ObjectType::kColumn ? bim::StructureKind::kColumn
             : type == synth::ObjectType::kBeam ? bim::StructureKind::kBeam
             : type == synth::ObjectType::kWall ? bim::StructureKind::kWall
                                                : bim::StructureKind::kSlab;
    e.centre = G(c);
    e.half_extents = h;
    out_.design.structure.push_back(e);
  }

  void AddStructure() {
    Box(synth::ObjectType::kFloor, {-0.2, -0.2, -0.3}, {10.2, 7.2, 0.0});
    Box(synth::ObjectType::kFloor, {-0.2, -0.2, 3.5}, {10.2, 7.2, 3.75});
    Box(synth::ObjectType::kBeam, {3.2, 0.0, 3.1}, {3.4, 7.0, 3.5});
    Box(synth::ObjectType::kColumn, {0.25, 0.25, 0.0}, {0.55, 0.55, 3.5});
    Box(synth::ObjectType::kColumn, {9.45, 6.45, 0.0}, {9.75, 6.75, 3.5});
    Box(synth::ObjectType::kWall, {0.0, 7.0, 0.0}, {10.0, 7.2, 3.5});
  }

  bim::DesignComponent Component(bim::DesignKind kind, bim::FittingKind fitting, const Vector3d& a,
                                 const Vector3d& b) {
    bim::DesignComponent c;
    c.guid = "guid-" + std::to_string(out_.design.components.size());
    c.kind = kind;
    c.fitting = fitting;
    c.start = G(a) + shift_;
    c.end = G(b) + shift_;
    return c;
  }

  void AddPort(bim::DesignComponent& c, const Vector3d& local, const Vector3d& dir) {
    bim::DesignPort p;
    p.position = G(local) + shift_;
    p.direction = dir;
    c.ports.push_back(p);
  }

  static bim::DesignSection Round(double r) {
    bim::DesignSection s;
    s.shape = bim::SectionShape::kRound;
    s.radius = r;
    return s;
  }

  int StraightPipe(synth::PipeRouter& r, double length) {
    const Vector3d a = r.position();
    auto id = r.Straight(length);
    if (!id.ok()) return -1;
    class_of_[*id] = bim::ScanClass::kPipe;
    bim::DesignComponent c = Component(bim::DesignKind::kPipeSegment, bim::FittingKind::kNone, a, r.position());
    c.section = Round(r.radius());
    out_.design.components.push_back(c);
    out_.segments.push_back({bim::DesignKind::kPipeSegment, G(a), G(r.position()), r.radius(), 0.0, 0.0});
    return static_cast<int>(out_.segments.size()) - 1;
  }

  Status AddPipeRun() {
    const catalog::PipeCatalog& cat = catalog::DefaultPipeCatalog();
    const catalog::PipeSize* nps6 = cat.FindNominal("NPS 6");
    const catalog::PipeSize* nps4 = cat.FindNominal("NPS 4");
    if (!nps6 || !nps4) return MakeError(ErrorCode::kInternal, "test scene: NPS 6 / NPS 4 not in the catalog");
    synth::PipeRouter main(scene_, "water", *nps6, {1.0, 1.5, 2.8}, Vector3d::UnitX(),
                           synth::StandardMaterial("painted_steel"));
    const int s0 = StraightPipe(main, 1.5);
    // Tee with a branch towards +y.
    const Vector3d t0 = main.position();
    const double c = synth::PipeRouter::TeeCentreToEnd(*nps6);
    auto branch = main.Tee(Vector3d::UnitY());
    if (!branch.ok()) return branch.error();
    class_of_[main.last()] = bim::ScanClass::kTee;
    const Vector3d tc = t0 + c * Vector3d::UnitX();
    bim::DesignComponent tee = Component(bim::DesignKind::kPipeFitting, bim::FittingKind::kTee, tc, tc);
    tee.section = Round(main.radius());
    tee.section2 = Round(main.radius());
    AddPort(tee, t0, -Vector3d::UnitX());
    AddPort(tee, main.position(), Vector3d::UnitX());
    AddPort(tee, branch->position(), Vector3d::UnitY());
    out_.design.components.push_back(tee);
    const int sb = StraightPipe(*branch, 1.2);
    const int s1 = StraightPipe(main, 1.0);
    out_.fittings.push_back({bim::FittingKind::kTee, false, G(tc), {s0, s1, sb}});
    // Reducer NPS 6 -> NPS 4.
    const Vector3d r0 = main.position();
    const double big = main.radius();
    auto red = main.Reduce(*nps4);
    if (!red.ok()) return red.error();
    class_of_[*red] = bim::ScanClass::kReducer;
    const Vector3d rc = 0.5 * (r0 + main.position());
    bim::DesignComponent reducer = Component(bim::DesignKind::kPipeFitting, bim::FittingKind::kReducer, rc, rc);
    reducer.section = Round(big);
    reducer.section2 = Round(main.radius());
    AddPort(reducer, r0, -Vector3d::UnitX());
    AddPort(reducer, main.position(), Vector3d::UnitX());
    out_.design.components.push_back(reducer);
    const int s2 = StraightPipe(main, 1.0);
    out_.fittings.push_back({bim::FittingKind::kReducer, false, G(rc), {s1, s2}});
    // Long-radius elbow towards +y.
    const Vector3d e0 = main.position(), d0 = main.direction();
    auto elbow = main.Bend(Vector3d::UnitY(), 0.5 * M_PI);
    if (!elbow.ok()) return elbow.error();
    class_of_[*elbow] = bim::ScanClass::kElbow;
    const double bend = synth::PipeRouter::BendRadius(*nps4);
    const Vector3d ec = e0 + bend * d0;
    bim::DesignComponent el = Component(bim::DesignKind::kPipeFitting, bim::FittingKind::kElbow, ec, ec);
    el.section = Round(main.radius());
    el.bend_radius = bend;
    el.bend_angle = 0.5 * M_PI;
    AddPort(el, e0, -d0);
    AddPort(el, main.position(), main.direction());
    out_.design.components.push_back(el);
    const int s3 = StraightPipe(main, 1.2);
    out_.fittings.push_back({bim::FittingKind::kElbow, false, G(ec), {s2, s3}});
    return Status::Ok();
  }

  Result<int32_t> DuctBox(synth::ObjectType type, const Vector3d& base, const Vector3d& axis, const Vector3d& u,
                          double length, double w, double h) {
    synth::PrismPlacement p;
    p.section = {{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}};
    p.base = base;
    p.axis = axis;
    p.u_axis = u;
    p.length = length;
    return synth::AddPrismObject(scene_, type, "duct", synth::StandardMaterial("galvanised_steel"), p);
  }

  Status AddDuctRun() {
    const double w = 0.5, h = 0.3, z = 2.5;
    auto a = DuctBox(synth::ObjectType::kPipe, {1.0, 4.5, z}, Vector3d::UnitX(), Vector3d::UnitY(), 4.0, w, h);
    auto e = DuctBox(synth::ObjectType::kElbow, {5.0, 4.5, z}, Vector3d::UnitX(), Vector3d::UnitY(), 0.5, w, h);
    auto b = DuctBox(synth::ObjectType::kPipe, {5.25, 4.25, z}, -Vector3d::UnitY(), Vector3d::UnitX(), 1.25, w, h);
    if (!a.ok() || !e.ok() || !b.ok()) return MakeError(ErrorCode::kInternal, "test scene: duct boxes");
    class_of_[*a] = class_of_[*b] = bim::ScanClass::kDuct;
    class_of_[*e] = bim::ScanClass::kElbow;
    bim::DesignSection rect;
    rect.shape = bim::SectionShape::kRectangular;
    rect.width = w;
    rect.height = h;
    const Vector3d a0(1.0, 4.5, z), a1(5.0, 4.5, z), ec(5.25, 4.5, z), b0(5.25, 4.25, z), b1(5.25, 3.0, z);
    bim::DesignComponent da = Component(bim::DesignKind::kDuctSegment, bim::FittingKind::kNone, a0, a1);
    da.section = rect;
    bim::DesignComponent de = Component(bim::DesignKind::kDuctFitting, bim::FittingKind::kElbow, ec, ec);
    de.section = rect;
    AddPort(de, a1, -Vector3d::UnitX());
    AddPort(de, b0, -Vector3d::UnitY());
    bim::DesignComponent db = Component(bim::DesignKind::kDuctSegment, bim::FittingKind::kNone, b0, b1);
    db.section = rect;
    out_.design.components.insert(out_.design.components.end(), {da, de, db});
    out_.segments.push_back({bim::DesignKind::kDuctSegment, G(a0), G(a1), 0.0, w, h});
    out_.segments.push_back({bim::DesignKind::kDuctSegment, G(b0), G(b1), 0.0, w, h});
    const int n = static_cast<int>(out_.segments.size());
    out_.fittings.push_back({bim::FittingKind::kElbow, true, G(ec), {n - 2, n - 1}});
    return Status::Ok();
  }

  void Rod(const Vector3d& bottom, double top_z) {
    auto rod = synth::CylinderSurface::Create(bottom, Vector3d::UnitZ(), 0.005, top_z - bottom.z());
    if (!rod.ok()) return;
    const int32_t id = scene_.AddObject(synth::ObjectType::kSupport, "hanger", synth::StandardMaterial("galvanised_steel"));
    scene_.AddSurface(id, std::make_shared<synth::CylinderSurface>(std::move(rod).value()));
    class_of_[id] = bim::ScanClass::kOther;
  }

  void AddHangers() {
    const double r6 = 0.5 * 0.1683;
    for (const double x : {1.8, 4.3}) Rod({x, 1.5, 2.8 + r6}, 3.5);
    Rod({2.641, 2.4, 2.8 + r6}, 3.5);
    // Duct trapeze: a 40 x 40 mm bar under the duct, rods at both ends.
    for (const double x : {2.0, 4.0}) {
      auto bar = DuctBox(synth::ObjectType::kSupport, {x, 4.08, 2.33}, Vector3d::UnitY(), -Vector3d::UnitX(), 0.84,
                         0.04, 0.04);
      if (bar.ok()) class_of_[*bar] = bim::ScanClass::kOther;
      for (const double y : {4.12, 4.88}) Rod({x, y, 2.35}, 3.5);
    }
  }

  Vector3d shift_;
  synth::Scene scene_;
  MepTestScan out_;
  std::map<int32_t, bim::ScanClass> class_of_;
};

// The scene scanned at `step_deg`, the design shifted by `design_shift` (m).
inline Result<MepTestScan> BuildMepTestScan(double step_deg = 0.2, const Vector3d& design_shift = Vector3d::Zero(),
                                            uint64_t seed = 11) {
  MepTestSceneBuilder builder(design_shift);
  return builder.Build(step_deg, seed);
}

}  // namespace asbuilt::bim_scan::testing
