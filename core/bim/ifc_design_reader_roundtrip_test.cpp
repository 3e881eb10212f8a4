// The reader against the project's own IFC4 MEP writer
// (ifc4_mep_design_writer.h): a DesignModel written and read back gives the
// same components, sections, end points, port connections and structure;
// and, georeferenced, corrections written by the updater read back in map
// coordinates.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "core/bim/ifc4_mep_design_writer.h"
#include "core/bim/ifc_design_reader.h"
#include "core/bim/ifc_update_writer.h"

namespace asbuilt::bim {
namespace {

using Eigen::Vector3d;

constexpr double kPoint = 1e-6;  // m, the brief's bound for end points through a file

DesignSection Round(double r) { return {SectionShape::kRound, r, 0, 0}; }
DesignSection Rect(double w, double h) { return {SectionShape::kRectangular, 0, w, h}; }

// A run at map coordinates: segment, 90 degree bend, segment, reducing tee
// (branch segment), reducer, segment; a duct with a mitred elbow; a wall
// and a column.
struct MepRun {
  DesignModel model;
  Vector3d origin{500000.0, 4000000.0, 100.0};

  int Add(DesignKind kind, FittingKind fitting, const DesignSection& s, const char* name, const Vector3d& a,
          const Vector3d& b, std::vector<std::pair<Vector3d, Vector3d>> ports) {
    DesignComponent c;
    c.kind = kind;
    c.fitting = fitting;
    c.section = s;
    c.name = name;
    c.start = a;
    c.end = b;
    for (const auto& [at, out] : ports) c.ports.push_back({0, "", at, out.normalized()});
    model.components.push_back(c);
    return static_cast<int>(model.components.size()) - 1;
  }
  int Segment(DesignKind kind, const DesignSection& s, const char* name, const Vector3d& a, const Vector3d& b) {
    return Add(kind, FittingKind::kNone, s, name, a, b, {{a, a - b}, {b, b - a}});
  }
  void Connect(int a, int b) { model.connections.push_back({a, b, ConnectionSource::kPorts, 0}); }

  MepRun() {
    const double r = 0.05715, r2 = 0.04445, bend = 0.1524, half = 0.1023;
    const Vector3d a = origin + Vector3d(1.234567, 2.345678, 3.2);
    const Vector3d b = a + Vector3d(2.5, 0, 0), corner = b + bend * Vector3d::UnitX(), c = corner + bend * Vector3d::UnitY();
    const int s1 = Segment(DesignKind::kPipeSegment, Round(r), "S1", a, b);
    const int e1 = Add(DesignKind::kPipeFitting, FittingKind::kElbow, Round(r), "E1", corner, corner,
                       {{b, -Vector3d::UnitX()}, {c, Vector3d::UnitY()}});
    model.components[static_cast<size_t>(e1)].bend_radius = bend;
    model.components[static_cast<size_t>(e1)].bend_angle = std::numbers::pi / 2;
    const Vector3d d = c + Vector3d(0, 1.75, 0), mid = d + half * Vector3d::UnitY();
    const int s2 = Segment(DesignKind::kPipeSegment, Round(r), "S2", c, d);
    const int t1 = Add(DesignKind::kPipeFitting, FittingKind::kTee, Round(r), "T1", mid, mid,
                       {{d, -Vector3d::UnitY()}, {mid + half * Vector3d::UnitY(), Vector3d::UnitY()},
                        {mid + half * Vector3d::UnitX(), Vector3d::UnitX()}});
    model.components[static_cast<size_t>(t1)].section2 = Round(r2);
    const int s3 = Segment(DesignKind::kPipeSegment, Round(r2), "S3", mid + half * Vector3d::UnitX(), mid + Vector3d(1.1, 0, 0));
    const Vector3d rs = mid + half * Vector3d::UnitY(), re = rs + 0.1 * Vector3d::UnitY();
    const int r1 = Add(DesignKind::kPipeFitting, FittingKind::kReducer, Round(r), "R1", (rs + re) / 2, (rs + re) / 2,
                       {{rs, -Vector3d::UnitY()}, {re, Vector3d::UnitY()}});
    model.components[static_cast<size_t>(r1)].section2 = Round(r2);
    const int s4 = Segment(DesignKind::kPipeSegment, Round(r2), "S4", re, re + Vector3d(0, 0.9, 0));
    for (auto [x, y] : {std::pair{s1, e1}, {e1, s2}, {s2, t1}, {t1, s3}, {t1, r1}, {r1, s4}}) Connect(x, y);

    const Vector3d da = origin + Vector3d(1.5, 8.25, 3.0), db = da + Vector3d(2.0, 0, 0), k = db + 0.4 * Vector3d::UnitX();
    const int d1 = Segment(DesignKind::kDuctSegment, Rect(0.6, 0.3), "D1", da, db);
    const int de = Add(DesignKind::kDuctFitting, FittingKind::kElbow, Rect(0.6, 0.3), "DE1", k, k,
                       {{db, -Vector3d::UnitX()}, {k - 0.4 * Vector3d::UnitY(), -Vector3d::UnitY()}});
    const int d2 = Segment(DesignKind::kDuctSegment, Rect(0.6, 0.3), "D2", k - 0.4 * Vector3d::UnitY(), k - Vector3d(0, 2.0, 0));
    Connect(d1, de);
    Connect(de, d2);

    StructuralElement wall;
    wall.kind = StructureKind::kWall;
    wall.centre = origin + Vector3d(4, -0.5, 2);
    wall.half_extents = Vector3d(4, 0.1, 2);
    model.structure.push_back(wall);
    StructuralElement column = wall;
    column.kind = StructureKind::kColumn;
    column.centre = origin + Vector3d(6, 5, 2);
    column.axes = Eigen::AngleAxisd(0.3, Vector3d::UnitZ()).toRotationMatrix();
    column.half_extents = Vector3d(0.2, 0.25, 2);
    model.structure.push_back(column);
  }
};

TEST(IfcDesignReaderRoundTrip, TheMepWritersDesignReadsBackTheSame) {
  MepRun run;
  IfcMepDesignInfo info;
  info.project.origin = run.origin;
  info.project.guid_key = "reader-roundtrip";
  DesignModel written;
  Result<std::string> text = WriteIfc4MepDesign(run.model, info, &written);
  ASSERT_TRUE(text.ok()) << text.error().message;
  Result<Step21File> file = Step21File::Parse(*text, "mep.ifc");
  ASSERT_TRUE(file.ok()) << file.error().message;
  Result<DesignModel> read = ReadIfcDesign(*file);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->schema, "IFC4");
  ASSERT_EQ(read->components.size(), written.components.size());
  std::map<std::string, int> index;  // guid -> read component
  for (size_t i = 0; i < read->components.size(); ++i) index[read->components[i].guid] = static_cast<int>(i);
  std::vector<int> read_of(written.components.size(), -1);
  for (size_t i = 0; i < written.components.size(); ++i) {
    const DesignComponent& w = written.components[i];
    ASSERT_EQ(index.count(w.guid), 1u) << w.name;
    read_of[i] = index[w.guid];
    const DesignComponent& r = read->components[static_cast<size_t>(read_of[i])];
    EXPECT_EQ(r.step_id, w.step_id) << w.name;
    EXPECT_EQ(r.ifc_type, w.ifc_type) << w.name;
    EXPECT_EQ(r.kind, w.kind) << w.name;
    EXPECT_EQ(r.fitting, w.fitting) << w.name;
    EXPECT_EQ(r.section.shape, w.section.shape) << w.name;
    EXPECT_NEAR(r.section.radius, w.section.radius, 1e-9) << w.name;
    EXPECT_NEAR(r.section.width, w.section.width, 1e-9) << w.name;
    EXPECT_NEAR(r.section.height, w.section.height, 1e-9) << w.name;
    if (w.fitting == FittingKind::kReducer || w.fitting == FittingKind::kTee) {
      EXPECT_NEAR(r.section2.radius, w.section2.radius, 1e-9) << w.name;
    }
    EXPECT_LT((r.start - w.start).norm(), kPoint) << w.name << ": " << r.start.transpose() << " vs " << w.start.transpose();
    EXPECT_LT((r.end - w.end).norm(), kPoint) << w.name;
    if (w.fitting == FittingKind::kElbow && w.bend_radius > 0) {
      EXPECT_NEAR(r.bend_radius, w.bend_radius, 1e-9) << w.name;
      EXPECT_NEAR(r.bend_angle, w.bend_angle, 1e-9) << w.name;
    }
    ASSERT_EQ(r.ports.size(), w.ports.size()) << w.name;
    for (size_t k = 0; k < w.ports.size(); ++k) {
      EXPECT_EQ(r.ports[k].step_id, w.ports[k].step_id) << w.name;
      EXPECT_LT((r.ports[k].position - w.ports[k].position).norm(), kPoint) << w.name << " port " << k;
      EXPECT_LT((r.ports[k].direction - w.ports[k].direction).norm(), 1e-6) << w.name << " port " << k;
    }
  }
  // The same graph, every edge from IfcRelConnectsPorts.
  ASSERT_EQ(read->connections.size(), written.connections.size());
  std::set<std::pair<int, int>> want, got;
  for (const DesignConnection& c : written.connections) want.insert(std::minmax(read_of[c.a], read_of[c.b]));
  for (const DesignConnection& c : read->connections) {
    EXPECT_EQ(c.source, ConnectionSource::kPorts);
    got.insert(std::minmax(c.a, c.b));
  }
  EXPECT_EQ(got, want);
  ASSERT_EQ(read->structure.size(), written.structure.size());
  for (size_t i = 0; i < written.structure.size(); ++i) {
    const StructuralElement& w = written.structure[i];
    const StructuralElement& r = read->structure[i];
    EXPECT_EQ(r.guid, w.guid);
    EXPECT_EQ(r.kind, w.kind);
    EXPECT_LT((r.centre - w.centre).norm(), kPoint) << i;
    // Same box: each read axis parallel to one written axis with the same half extent.
    for (int k = 0; k < 3; ++k) {
      int match = -1;
      for (int j = 0; j < 3; ++j)
        if (std::abs(std::abs(r.axes.col(k).dot(w.axes.col(j))) - 1) < 1e-9) match = j;
      ASSERT_GE(match, 0) << i;
      EXPECT_NEAR(r.half_extents[k], w.half_extents[match], 1e-9) << i;
    }
  }
}

}  // namespace
}  // namespace asbuilt::bim

namespace asbuilt::bim {
namespace {

// Map coordinates end to end: a design written with an IfcMapConversion
// (x = 500000 m), read, corrected, written and read again keeps the
// as-built end points to far below a millimetre.
TEST(IfcDesignReaderRoundTrip, GeoreferencedCorrectionsKeepMapCoordinates) {
  MepRun run;
  IfcMepDesignInfo info;
  info.project.origin = run.origin;
  info.project.crs = "EPSG:32633";
  info.project.guid_key = "reader-roundtrip-georef";
  Result<std::string> text = WriteIfc4MepDesign(run.model, info);
  ASSERT_TRUE(text.ok()) << text.error().message;
  ASSERT_NE(text->find("IFCMAPCONVERSION"), std::string::npos);
  Result<Step21File> file = Step21File::Parse(*text, "georef.ifc");
  ASSERT_TRUE(file.ok());
  Result<DesignModel> design = ReadIfcDesign(*file);
  ASSERT_TRUE(design.ok()) << design.error().message;
  std::vector<ComponentUpdate> updates;
  for (const DesignComponent& c : design->components) {
    ComponentUpdate u;
    u.status = UpdateStatus::kCorrected;
    u.design_step_id = c.step_id;
    u.guid = c.guid;
    u.kind = c.kind;
    u.start = c.start + Vector3d(0.0123, -0.0456, 0.0789);
    u.end = c.kind == DesignKind::kPipeSegment || c.kind == DesignKind::kDuctSegment ? Vector3d(c.end + Vector3d(-0.031, 0.042, -0.053))
                                                                                       : u.start;
    updates.push_back(u);
  }
  Result<std::string> updated = WriteUpdatedIfc(*file, *design, updates);
  ASSERT_TRUE(updated.ok()) << updated.error().message;
  Result<Step21File> again = Step21File::Parse(*updated, "georef-updated.ifc");
  ASSERT_TRUE(again.ok());
  Result<DesignModel> reread = ReadIfcDesign(*again);
  ASSERT_TRUE(reread.ok()) << reread.error().message;
  ASSERT_EQ(reread->components.size(), design->components.size());
  for (size_t i = 0; i < updates.size(); ++i) {
    const DesignComponent& c = reread->components[i];
    ASSERT_EQ(c.guid, updates[i].guid);
    if (c.kind != DesignKind::kPipeSegment && c.kind != DesignKind::kDuctSegment) continue;
    EXPECT_GT(c.start.x(), 500000.0);
    EXPECT_LT((c.start - updates[i].start).norm(), 1e-8) << c.name;
    EXPECT_LT((c.end - updates[i].end).norm(), 1e-8) << c.name;
    const DesignSection& was = design->components[i].section;
    EXPECT_EQ(c.section.shape, was.shape) << c.name;
    EXPECT_NEAR(c.section.radius, was.radius, 1e-12) << c.name;
    EXPECT_NEAR(c.section.width, was.width, 1e-12) << c.name;  // a duct's width stays horizontal
    EXPECT_NEAR(c.section.height, was.height, 1e-12) << c.name;
  }
  // Fittings keep their body and move with their placement: their ports moved by the correction.
  for (size_t i = 0; i < updates.size(); ++i) {
    const DesignComponent& before = design->components[i];
    if (before.kind == DesignKind::kPipeSegment || before.kind == DesignKind::kDuctSegment) continue;
    const DesignComponent& after = reread->components[i];
    ASSERT_EQ(after.ports.size(), before.ports.size());
    for (size_t k = 0; k < before.ports.size(); ++k)
      EXPECT_LT((after.ports[k].position - before.ports[k].position - Vector3d(0.0123, -0.0456, 0.0789)).norm(), 1e-8)
          << before.name;
  }
}

}  // namespace
}  // namespace asbuilt::bim
