#include "core/bim/ifc_design_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <set>

#include "core/bim/ifc_design_reader_test_files.h"
#include "tests/support/test_support.h"

namespace asbuilt::bim {
namespace {

using testing::IfcTestFile;

constexpr double kExact = 1e-9;   // m: small coordinates
constexpr double kGeoref = 1e-8;  // m: 4e6 m coordinates (a few ulp of the doubles)

Result<DesignModel> Read(const std::string& text, const std::string& name = "t.ifc") {
  Result<Step21File> f = Step21File::Parse(text, name);
  if (!f.ok()) return f.error();
  return ReadIfcDesign(*f);
}

const DesignComponent* ByName(const DesignModel& m, const std::string& name) {
  for (const DesignComponent& c : m.components)
    if (c.name == name) return &c;
  return nullptr;
}

void ExpectNear(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tol, const std::string& what) {
  EXPECT_LT((got - want).norm(), tol) << what << ": got " << got.transpose() << " want " << want.transpose();
}

// IFC4, millimetres, a site at map-size coordinates, a storey turned 90
// degrees: a tilted extrusion, a faceted 16-gon pipe (PCA), a rectangular
// faceted duct, and a wall.
std::string Ifc4Georeferenced() {
  IfcTestFile f("IFC4", "IFCSIUNIT(*,.LENGTHUNIT.,.MILLI.,.METRE.)", "((500000000.,4000000000.,100000.))",
                "((1000.,2000.,3000.))", "(0.,1.,0.)");
  // Extruded pipe: start (0,0,50) mm in its frame, direction (0,0.6,0.8), 1000 mm, r 25 mm.
  const int prof = f.Add("IFCCIRCLEPROFILEDEF(.AREA.,$,$,25.)");
  const int pos = f.Add("IFCAXIS2PLACEMENT3D(" + IfcTestFile::R(f.Add("IFCCARTESIANPOINT((0.,0.,50.))")) + ",$,$)");
  const int dir = f.Add("IFCDIRECTION((0.,0.6,0.8))");
  const int solid = f.Add("IFCEXTRUDEDAREASOLID(" + IfcTestFile::R(prof) + "," + IfcTestFile::R(pos) + "," +
                          IfcTestFile::R(dir) + ",1000.)");
  const int pipe = f.Add("IFCPIPESEGMENT(" + f.Guid() + "," + IfcTestFile::R(f.owner) + ",'extruded',$,$," +
                         IfcTestFile::R(f.Placement("((100.,0.,0.))")) + "," + IfcTestFile::R(f.Shape(IfcTestFile::R(solid))) +
                         ",$,.RIGIDSEGMENT.)");
  f.Contain(pipe);
  // Faceted 16-gon prism, radius 50 mm, along local X from 0 to 2000 mm.
  std::vector<int> near, far;
  for (int k = 0; k < 16; ++k) {
    const double phi = 2 * std::numbers::pi * k / 16;
    char p[128];
    std::snprintf(p, sizeof p, "IFCCARTESIANPOINT((%.17g,%.17g,%.17g))", 0.0, 50 * std::cos(phi), 50 * std::sin(phi));
    near.push_back(f.Add(p));
    std::snprintf(p, sizeof p, "IFCCARTESIANPOINT((%.17g,%.17g,%.17g))", 2000.0, 50 * std::cos(phi), 50 * std::sin(phi));
    far.push_back(f.Add(p));
  }
  std::string faces;
  for (int k = 0; k < 16; ++k) {
    const int n = (k + 1) % 16;
    const int loop = f.Add("IFCPOLYLOOP((" + IfcTestFile::R(near[k]) + "," + IfcTestFile::R(near[n]) + "," +
                           IfcTestFile::R(far[n]) + "," + IfcTestFile::R(far[k]) + "))");
    const int face = f.Add("IFCFACE((" + IfcTestFile::R(f.Add("IFCFACEOUTERBOUND(" + IfcTestFile::R(loop) + ",.T.)")) + "))");
    faces += (faces.empty() ? "" : ",") + IfcTestFile::R(face);
  }
  const int brep = f.Add("IFCFACETEDBREP(" + IfcTestFile::R(f.Add("IFCCLOSEDSHELL((" + faces + "))")) + ")");
  const int faceted = f.Add("IFCPIPESEGMENT(" + f.Guid() + "," + IfcTestFile::R(f.owner) + ",'faceted',$,$," +
                            IfcTestFile::R(f.Placement("((0.,500.,0.))")) + "," +
                            IfcTestFile::R(f.Shape(IfcTestFile::R(brep), "Brep")) + ",$,.RIGIDSEGMENT.)");
  f.Contain(faceted);
  // Rectangular duct 400 x 200 mm as a triangulated box 3000 mm along local X.
  const int coords = f.Add(
      "IFCCARTESIANPOINTLIST3D(((0.,-200.,-100.),(0.,200.,-100.),(0.,200.,100.),(0.,-200.,100.),"
      "(3000.,-200.,-100.),(3000.,200.,-100.),(3000.,200.,100.),(3000.,-200.,100.)))");
  const int tfs = f.Add("IFCTRIANGULATEDFACESET(" + IfcTestFile::R(coords) + ",$,.T.,((1,2,3),(1,3,4),(5,6,7),(5,7,8)),$)");
  const int duct = f.Add("IFCDUCTSEGMENT(" + f.Guid() + "," + IfcTestFile::R(f.owner) + ",'duct',$,$," +
                         IfcTestFile::R(f.Placement("((0.,-1000.,500.))")) + "," +
                         IfcTestFile::R(f.Shape(IfcTestFile::R(tfs), "Tessellation")) + ",$,.RIGIDSEGMENT.)");
  f.Contain(duct);
  // A wall: 5000 x 200 mm footprint, 3000 mm high.
  const int rect = f.Add("IFCRECTANGLEPROFILEDEF(.AREA.,$," +
                         IfcTestFile::R(f.Add("IFCAXIS2PLACEMENT2D(" + IfcTestFile::R(f.Add("IFCCARTESIANPOINT((2500.,100.))")) + ",$)")) +
                         ",5000.,200.)");
  const int wall_solid = f.Add("IFCEXTRUDEDAREASOLID(" + IfcTestFile::R(rect) + "," +
                               IfcTestFile::R(f.Add("IFCAXIS2PLACEMENT3D(" + IfcTestFile::R(f.Add("IFCCARTESIANPOINT((0.,0.,0.))")) + ",$,$)")) +
                               "," + IfcTestFile::R(f.Add("IFCDIRECTION((0.,0.,1.))")) + ",3000.)");
  f.Add("IFCWALL(" + f.Guid() + "," + IfcTestFile::R(f.owner) + ",'wall',$,$," + IfcTestFile::R(f.Placement("((0.,0.,0.))")) +
        "," + IfcTestFile::R(f.Shape(IfcTestFile::R(wall_solid))) + ",$,.STANDARD.)");
  return f.Text();
}

// Storey frame: origin site + (1, 2, 3) m, local x -> global y.
Eigen::Vector3d StoreyToGlobal(const Eigen::Vector3d& local_m) {
  const Eigen::Vector3d origin(500000.0 + 1.0, 4000000.0 + 2.0, 100.0 + 3.0);
  return origin + Eigen::Vector3d(-local_m.y(), local_m.x(), local_m.z());
}

TEST(IfcDesignReader, ComposesPlacementsInMillimetresAtMapCoordinates) {
  Result<DesignModel> m = Read(Ifc4Georeferenced());
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->schema, "IFC4");
  EXPECT_EQ(m->length_unit_m, 0.001);
  ASSERT_EQ(m->components.size(), 3u);
  const DesignComponent* pipe = ByName(*m, "extruded");
  ASSERT_NE(pipe, nullptr);
  EXPECT_EQ(pipe->kind, DesignKind::kPipeSegment);
  EXPECT_EQ(pipe->ifc_type, "IFCPIPESEGMENT");
  EXPECT_EQ(pipe->guid.size(), 22u);
  const Eigen::Vector3d start = StoreyToGlobal({0.1, 0.0, 0.05});
  ExpectNear(pipe->start, start, kGeoref, "extrusion start");
  ExpectNear(pipe->end, start + Eigen::Vector3d(-0.6, 0.0, 0.8), kGeoref, "extrusion end");
  EXPECT_EQ(pipe->section.shape, SectionShape::kRound);
  EXPECT_NEAR(pipe->section.radius, 0.025, 1e-15);
}

TEST(IfcDesignReader, SizesFacetedAndTessellatedBodiesByPrincipalAxes) {
  Result<DesignModel> m = Read(Ifc4Georeferenced());
  ASSERT_TRUE(m.ok()) << m.error().message;
  const DesignComponent* faceted = ByName(*m, "faceted");
  ASSERT_NE(faceted, nullptr);
  EXPECT_EQ(faceted->section.shape, SectionShape::kRound);
  EXPECT_NEAR(faceted->section.radius, 0.05, 1e-9);
  const Eigen::Vector3d a = StoreyToGlobal({0, 0.5, 0}), b = StoreyToGlobal({2.0, 0.5, 0});
  const bool forward = (faceted->start - a).norm() < (faceted->start - b).norm();
  ExpectNear(forward ? faceted->start : faceted->end, a, kGeoref, "faceted start");
  ExpectNear(forward ? faceted->end : faceted->start, b, kGeoref, "faceted end");
  const DesignComponent* duct = ByName(*m, "duct");
  ASSERT_NE(duct, nullptr);
  EXPECT_EQ(duct->kind, DesignKind::kDuctSegment);
  EXPECT_EQ(duct->section.shape, SectionShape::kRectangular);
  EXPECT_NEAR(duct->section.width, 0.4, 1e-9);  // horizontal side
  EXPECT_NEAR(duct->section.height, 0.2, 1e-9);
  EXPECT_NEAR((duct->end - duct->start).norm(), 3.0, 1e-9);
  ASSERT_EQ(m->structure.size(), 1u);
  const StructuralElement& wall = m->structure[0];
  EXPECT_EQ(wall.kind, StructureKind::kWall);
  ExpectNear(wall.centre, StoreyToGlobal({2.5, 0.1, 1.5}), kGeoref, "wall centre");
  std::vector<double> half(wall.half_extents.data(), wall.half_extents.data() + 3);
  std::sort(half.begin(), half.end());
  EXPECT_NEAR(half[0], 0.1, 1e-9);
  EXPECT_NEAR(half[1], 1.5, 1e-9);
  EXPECT_NEAR(half[2], 2.5, 1e-9);
  // No ports anywhere: connections (none touch here) are geometric and the notes say so.
  ASSERT_FALSE(m->notes.empty());
  EXPECT_NE(m->notes[0].find("no IfcDistributionPort"), std::string::npos) << m->notes[0];
}

// IFC2X3, metres: IfcFlowSegment / IfcFlowFitting typed through
// IfcRelDefinesByType; a mapped revolved bend (90 degrees, R 0.1 m); a
// mapped, scaled hollow-pipe extrusion; a rectangular hollow duct; a cable.
std::string Ifc2x3Mapped() {
  IfcTestFile f("IFC2X3", "IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)", "((0.,0.,0.))", "((0.,0.,0.))");
  using R = IfcTestFile;
  const auto point2 = [&](const char* xy) { return R::R(f.Add(std::string("IFCCARTESIANPOINT") + xy)); };
  const auto pos2 = [&](const char* xy) { return R::R(f.Add("IFCAXIS2PLACEMENT2D(" + point2(xy) + ",$)")); };
  const auto origin3 = [&](const char* xyz) {
    return R::R(f.Add("IFCAXIS2PLACEMENT3D(" + R::R(f.Add(std::string("IFCCARTESIANPOINT") + xyz)) + ",$,$)"));
  };
  // Bend: profile r 0.02 at x 0.1, revolved 90 degrees about the Y axis.
  const int bend_profile = f.Add("IFCCIRCLEPROFILEDEF(.AREA.,$," + pos2("((0.1,0.))") + ",0.02)");
  const int axis1 = f.Add("IFCAXIS1PLACEMENT(" + point2("((0.,0.,0.))") + "," + R::R(f.Add("IFCDIRECTION((0.,1.,0.))")) + ")");
  const int revolved = f.Add("IFCREVOLVEDAREASOLID(" + R::R(bend_profile) + "," + origin3("((0.,0.,0.))") + "," + R::R(axis1) +
                             ",1.5707963267948966)");
  const int bend_rep = f.Add("IFCSHAPEREPRESENTATION(" + R::R(f.context) + ",'Body','SweptSolid',(" + R::R(revolved) + "))");
  const int bend_map = f.Add("IFCREPRESENTATIONMAP(" + origin3("((0.,0.,0.5))") + "," + R::R(bend_rep) + ")");
  const int op = f.Add("IFCCARTESIANTRANSFORMATIONOPERATOR3D(" + R::R(f.Add("IFCDIRECTION((0.,1.,0.))")) + "," +
                       R::R(f.Add("IFCDIRECTION((-1.,0.,0.))")) + "," + point2("((1.,2.,3.))") + ",1.,$)");
  const int bend_item = f.Add("IFCMAPPEDITEM(" + R::R(bend_map) + "," + R::R(op) + ")");
  const int bend = f.Add("IFCFLOWFITTING(" + f.Guid() + "," + R::R(f.owner) + ",'bend',$,$," + R::R(f.Placement("((10.,20.,0.))")) +
                         "," + R::R(f.Shape(R::R(bend_item), "MappedRepresentation")) + ",$)");
  // Pipe: hollow profile r 0.01, 0.5 m, mapped with scale 2 -> r 0.02, 1 m, up from the bend's start.
  const int hollow = f.Add("IFCCIRCLEHOLLOWPROFILEDEF(.AREA.,$," + pos2("((0.,0.))") + ",0.01,0.002)");
  const int pipe_solid = f.Add("IFCEXTRUDEDAREASOLID(" + R::R(hollow) + "," + origin3("((0.,0.,0.))") + "," +
                               R::R(f.Add("IFCDIRECTION((0.,0.,1.))")) + ",0.5)");
  const int pipe_rep = f.Add("IFCSHAPEREPRESENTATION(" + R::R(f.context) + ",'Body','SweptSolid',(" + R::R(pipe_solid) + "))");
  const int pipe_map = f.Add("IFCREPRESENTATIONMAP(" + origin3("((0.,0.,0.))") + "," + R::R(pipe_rep) + ")");
  const int scale2 = f.Add("IFCCARTESIANTRANSFORMATIONOPERATOR3D($,$," + point2("((0.,0.,0.))") + ",2.,$)");
  const int pipe_item = f.Add("IFCMAPPEDITEM(" + R::R(pipe_map) + "," + R::R(scale2) + ")");
  const int pipe = f.Add("IFCFLOWSEGMENT(" + f.Guid() + "," + R::R(f.owner) + ",'pipe',$,$," +
                         R::R(f.Placement("((11.,22.1,3.5))")) + "," + R::R(f.Shape(R::R(pipe_item), "MappedRepresentation")) + ",$)");
  // Duct: hollow rectangle 0.3 x 0.5 (profile X vertical here), 2 m along global X.
  const int rect = f.Add("IFCRECTANGLEHOLLOWPROFILEDEF(.AREA.,$," +
                         R::R(f.Add("IFCAXIS2PLACEMENT2D(" + point2("((0.,0.))") + "," + R::R(f.Add("IFCDIRECTION((0.,1.))")) + ")")) +
                         ",0.3,0.5,0.01,$,$)");
  const int duct_solid = f.Add("IFCEXTRUDEDAREASOLID(" + R::R(rect) + "," +
                               R::R(f.Add("IFCAXIS2PLACEMENT3D(" + point2("((0.,0.,0.))") + "," + R::R(f.Add("IFCDIRECTION((1.,0.,0.))")) +
                                          "," + R::R(f.Add("IFCDIRECTION((0.,1.,0.))")) + ")")) +
                               "," + R::R(f.Add("IFCDIRECTION((0.,0.,1.))")) + ",2.)");
  const int duct = f.Add("IFCFLOWSEGMENT(" + f.Guid() + "," + R::R(f.owner) + ",'duct',$,$," + R::R(f.Placement("((0.,5.,2.))")) +
                         "," + R::R(f.Shape(R::R(duct_solid))) + ",$)");
  const int cable = f.Add("IFCFLOWSEGMENT(" + f.Guid() + "," + R::R(f.owner) + ",'cable',$,$," + R::R(f.Placement("((0.,9.,2.))")) +
                          "," + R::R(f.Shape(R::R(duct_solid))) + ",$)");
  const auto type = [&](const std::string& entity, int element) {
    const int t = f.Add(entity + "(" + f.Guid() + "," + R::R(f.owner) + ",'t',$,$,$,$,$,$,.NOTDEFINED.)");
    f.Add("IFCRELDEFINESBYTYPE(" + f.Guid() + "," + R::R(f.owner) + ",$,$,(" + R::R(element) + ")," + R::R(t) + ")");
  };
  f.Add("IFCRELDEFINESBYTYPE(" + f.Guid() + "," + R::R(f.owner) + ",$,$,(" + R::R(bend) + ")," +
        R::R(f.Add("IFCPIPEFITTINGTYPE(" + f.Guid() + "," + R::R(f.owner) + ",'b',$,$,$,$,$,$,.BEND.)")) + ")");
  type("IFCPIPESEGMENTTYPE", pipe);
  type("IFCDUCTSEGMENTTYPE", duct);
  type("IFCCABLESEGMENTTYPE", cable);
  for (int e : {bend, pipe, duct, cable}) f.Contain(e);
  return f.Text();
}

TEST(IfcDesignReader, ReadsMappedRevolvedBendsAndScaledExtrusionsInIfc2x3) {
  Result<DesignModel> m = Read(Ifc2x3Mapped());
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->schema, "IFC2X3");
  ASSERT_EQ(m->components.size(), 3u);  // the cable is not a pipe
  const DesignComponent* bend = ByName(*m, "bend");
  ASSERT_NE(bend, nullptr);
  EXPECT_EQ(bend->kind, DesignKind::kPipeFitting);
  EXPECT_EQ(bend->fitting, FittingKind::kElbow);
  ExpectNear(bend->start, {11.0, 22.1, 3.4}, kExact, "bend corner");
  EXPECT_NEAR(bend->bend_radius, 0.1, 1e-12);
  EXPECT_NEAR(bend->bend_angle, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(bend->section.radius, 0.02, 1e-15);
  const DesignComponent* pipe = ByName(*m, "pipe");
  ASSERT_NE(pipe, nullptr);
  EXPECT_EQ(pipe->ifc_type, "IFCFLOWSEGMENT");
  ExpectNear(pipe->start, {11.0, 22.1, 3.5}, kExact, "pipe start");
  ExpectNear(pipe->end, {11.0, 22.1, 4.5}, kExact, "pipe end");
  EXPECT_NEAR(pipe->section.radius, 0.02, 1e-15);
  const DesignComponent* duct = ByName(*m, "duct");
  ASSERT_NE(duct, nullptr);
  EXPECT_EQ(duct->kind, DesignKind::kDuctSegment);
  ExpectNear(duct->start, {0.0, 5.0, 2.0}, kExact, "duct start");
  ExpectNear(duct->end, {2.0, 5.0, 2.0}, kExact, "duct end");
  EXPECT_EQ(duct->section.shape, SectionShape::kRectangular);
  EXPECT_NEAR(duct->section.width, 0.5, 1e-15);   // the horizontal side (profile Y here)
  EXPECT_NEAR(duct->section.height, 0.3, 1e-15);
  // The pipe's start touches the bend's body: one geometric connection.
  ASSERT_EQ(m->connections.size(), 1u);
  EXPECT_EQ(m->connections[0].source, ConnectionSource::kGeometry);
  bool cable_noted = false;
  for (const std::string& n : m->notes) cable_noted = cable_noted || n.find("IFCCABLESEGMENTTYPE") != std::string::npos;
  EXPECT_TRUE(cable_noted);
}

// IFC4 with ports: two pipes meeting at an undeclared fitting (L shape),
// one IfcRelConnectsPorts, the other pair left for geometry.
std::string Ifc4Ports(bool connect_both) {
  IfcTestFile f("IFC4", "IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)", "((0.,0.,0.))", "((0.,0.,0.))");
  using R = IfcTestFile;
  const auto pipe = [&](const char* name, const char* at, const char* z, double length, const char* radius) {
    const int prof = f.Add(std::string("IFCCIRCLEPROFILEDEF(.AREA.,$,$,") + radius + ")");
    const int solid = f.Add("IFCEXTRUDEDAREASOLID(" + R::R(prof) + ",$," + R::R(f.Add("IFCDIRECTION((0.,0.,1.))")) + "," +
                            std::to_string(length) + ")");
    const int placement = f.Placement(at, z, z[2] == '0' && z[4] == '0' ? "(1.,0.,0.)" : "(0.,0.,1.)");
    const int e = f.Add("IFCPIPESEGMENT(" + f.Guid() + "," + R::R(f.owner) + ",'" + name + "',$,$," + R::R(placement) + "," +
                        R::R(f.Shape(R::R(solid))) + ",$,.RIGIDSEGMENT.)");
    f.Contain(e);
    return std::pair{e, placement};
  };
  // Pipe A along +X from (0,0,3) to (2,0,3); pipe B along +Y from (2.2,0.2,3) to (2.2,3.2,3).
  const auto [a, a_place] = pipe("A", "((0.,0.,3.))", "(1.,0.,0.)", 2.0, "0.05");
  const auto [b, b_place] = pipe("B", "((2.2,0.2,3.))", "(0.,1.,0.)", 3.0, "0.04");  // a reducing elbow
  const int fitting_place = f.Placement("((2.2,0.,3.))");
  const int fitting = f.Add("IFCPIPEFITTING(" + f.Guid() + "," + R::R(f.owner) + ",'elbow',$,$," + R::R(fitting_place) +
                            ",$,$,.NOTDEFINED.)");
  f.Contain(fitting);
  const auto port = [&](int host, int host_place, const char* at) {
    const int pl = f.Add("IFCLOCALPLACEMENT(" + R::R(host_place) + "," +
                         R::R(f.Add("IFCAXIS2PLACEMENT3D(" + R::R(f.Add(std::string("IFCCARTESIANPOINT") + at)) + ",$,$)")) + ")");
    const int p = f.Add("IFCDISTRIBUTIONPORT(" + f.Guid() + "," + R::R(f.owner) + ",'port',$,$," + R::R(pl) + ",$,.SOURCEANDSINK.,$,$)");
    f.Add("IFCRELNESTS(" + f.Guid() + "," + R::R(f.owner) + ",$,$," + R::R(host) + ",(" + R::R(p) + "))");
    return p;
  };
  const int a0 = port(a, a_place, "((0.,0.,0.))"), a1 = port(a, a_place, "((0.,0.,2.))");
  const int b0 = port(b, b_place, "((0.,0.,0.))");
  port(b, b_place, "((0.,0.,3.))");
  const int f0 = port(fitting, fitting_place, "((-0.2,0.,0.))"), f1 = port(fitting, fitting_place, "((0.,0.2,0.))");
  (void)a0;
  f.Add("IFCRELCONNECTSPORTS(" + f.Guid() + "," + R::R(f.owner) + ",$,$," + R::R(a1) + "," + R::R(f0) + ",$)");
  if (connect_both) f.Add("IFCRELCONNECTSPORTS(" + f.Guid() + "," + R::R(f.owner) + ",$,$," + R::R(f1) + "," + R::R(b0) + ",$)");
  return f.Text();
}

TEST(IfcDesignReader, ConnectsByPortsAndInfersTheFittingKindFromThem) {
  Result<DesignModel> m = Read(Ifc4Ports(true));
  ASSERT_TRUE(m.ok()) << m.error().message;
  ASSERT_EQ(m->components.size(), 3u);
  ASSERT_EQ(m->connections.size(), 2u);
  for (const DesignConnection& c : m->connections) {
    EXPECT_EQ(c.source, ConnectionSource::kPorts);
    EXPECT_GT(c.rel_step_id, 0);
  }
  const DesignComponent* elbow = ByName(*m, "elbow");
  ASSERT_NE(elbow, nullptr);
  EXPECT_EQ(elbow->fitting, FittingKind::kElbow);  // NOTDEFINED, two ports at 90 degrees
  ExpectNear(elbow->start, {2.2, 0.0, 3.0}, kExact, "elbow centre = where the axes meet");
  EXPECT_NEAR(elbow->section.radius, 0.05, 1e-15);  // from its neighbours, the larger
  EXPECT_EQ(elbow->section2.shape, SectionShape::kUnknown);  // only tees and reducers have one
  ASSERT_EQ(elbow->ports.size(), 2u);
  ExpectNear(elbow->ports[0].position, {2.0, 0.0, 3.0}, kExact, "fitting port");
  ExpectNear(elbow->ports[0].direction, {-1.0, 0.0, 0.0}, 1e-12, "port direction");
  const DesignComponent* a = ByName(*m, "A");
  ExpectNear(a->end, {2.0, 0.0, 3.0}, kExact, "A end");
  ExpectNear(a->ports[1].direction, {1.0, 0.0, 0.0}, 1e-12, "segment port points out of its end");
}

TEST(IfcDesignReader, CompletesPartialPortConnectionsFromFreePortsAndSaysSo) {
  Result<DesignModel> m = Read(Ifc4Ports(false));
  ASSERT_TRUE(m.ok()) << m.error().message;
  ASSERT_EQ(m->connections.size(), 2u);
  EXPECT_EQ(m->connections[0].source, ConnectionSource::kPorts);
  EXPECT_EQ(m->connections[1].source, ConnectionSource::kGeometry);
  bool said = false;
  for (const std::string& n : m->notes) said = said || n.find("partial port connections: 1 more inferred from the ends of free ports") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(IfcDesignReader, RejectsUnsupportedSchemasFilesWithoutPipesAndBrokenReferences) {
  std::string ifc4x3 = Ifc4Ports(true);
  ifc4x3.replace(ifc4x3.find("('IFC4')"), 8, "('IFC4X3')");
  Result<DesignModel> m = Read(ifc4x3);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kUnsupportedFormat);
  EXPECT_NE(m.error().message.find("IFC4X3"), std::string::npos);

  IfcTestFile empty("IFC4", "IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)", "((0.,0.,0.))", "((0.,0.,0.))");
  m = Read(empty.Text());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(m.error().message.find("no pipe or duct components"), std::string::npos);

  std::string dangling = Ifc4Ports(true);
  const size_t at = dangling.find("IFCPIPESEGMENT(");
  const size_t placement = dangling.find(",#", dangling.find("$,$,", at) + 3);
  dangling.replace(placement, 2, ",#9");
  dangling.insert(placement + 2, "9999");
  m = Read(dangling, "dangling.ifc");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(m.error().message.find("dangling.ifc: #9999"), std::string::npos) << m.error().message;

  Result<DesignModel> missing = ReadIfcDesignFile("/nonexistent/design.ifc");
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
}

// Undeclared fittings without body or ports: pipes ending at their origin.
std::string UndeclaredFittings() {
  IfcTestFile f("IFC4", "IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)", "((0.,0.,0.))", "((0.,0.,0.))");
  using R = IfcTestFile;
  const auto pipe = [&](const char* name, const char* at, const char* z, double radius, double length) {
    char prof[96], solid_args[32];
    std::snprintf(prof, sizeof prof, "IFCCIRCLEPROFILEDEF(.AREA.,$,$,%.17g)", radius);
    std::snprintf(solid_args, sizeof solid_args, ",%.17g)", length);
    const int solid = f.Add("IFCEXTRUDEDAREASOLID(" + R::R(f.Add(prof)) + ",$," + R::R(f.Add("IFCDIRECTION((0.,0.,1.))")) + solid_args);
    const std::string x = std::string(z) == "(0.,0.,1.)" ? "(1.,0.,0.)" : "(0.,0.,1.)";
    f.Contain(f.Add("IFCPIPESEGMENT(" + f.Guid() + "," + R::R(f.owner) + ",'" + name + "',$,$," + R::R(f.Placement(at, z, x)) +
                    "," + R::R(f.Shape(R::R(solid))) + ",$,.RIGIDSEGMENT.)"));
  };
  const auto fitting = [&](const char* name, const char* at) {
    f.Contain(f.Add("IFCPIPEFITTING(" + f.Guid() + "," + R::R(f.owner) + ",'" + name + "',$,$," + R::R(f.Placement(at)) +
                    ",$,$,.USERDEFINED.)"));
  };
  // Tee at (5,0,1): run along X, branch up.
  fitting("tee", "((5.,0.,1.))");
  pipe("run-in", "((3.,0.,1.))", "(1.,0.,0.)", 0.05, 2.0);
  pipe("run-out", "((5.,0.,1.))", "(1.,0.,0.)", 0.05, 2.0);
  pipe("branch", "((5.,0.,1.))", "(0.,0.,1.)", 0.03, 1.0);
  // Reducer at (0,10,1): 0.05 in, 0.03 out along Y.
  fitting("reducer", "((0.,10.,1.))");
  pipe("big", "((0.,8.,1.))", "(0.,1.,0.)", 0.05, 2.0);
  pipe("small", "((0.,10.,1.))", "(0.,1.,0.)", 0.03, 2.0);
  return f.Text();
}

TEST(IfcDesignReader, UndeclaredFittingsTakeTheirKindFromTheirConnections) {
  Result<DesignModel> m = Read(UndeclaredFittings());
  ASSERT_TRUE(m.ok()) << m.error().message;
  ASSERT_EQ(m->components.size(), 7u);
  EXPECT_EQ(m->connections.size(), 5u);
  const DesignComponent* tee = ByName(*m, "tee");
  ASSERT_NE(tee, nullptr);
  EXPECT_EQ(tee->fitting, FittingKind::kTee);
  ExpectNear(tee->start, {5.0, 0.0, 1.0}, kExact, "tee centre");
  EXPECT_NEAR(tee->section.radius, 0.05, 1e-15);
  EXPECT_NEAR(tee->section2.radius, 0.03, 1e-15);
  const DesignComponent* reducer = ByName(*m, "reducer");
  ASSERT_NE(reducer, nullptr);
  EXPECT_EQ(reducer->fitting, FittingKind::kReducer);
  EXPECT_NEAR(reducer->section.radius, 0.05, 1e-15);
  EXPECT_NEAR(reducer->section2.radius, 0.03, 1e-15);
  ExpectNear(reducer->start, {0.0, 10.0, 1.0}, kExact, "reducer at its placement (in-line axes do not meet)");
}

TEST(IfcDesignReader, AppliesConversionBasedUnitsAndTheMapConversion) {
  // Feet (IfcConversionBasedUnit of the metre), and an IfcMapConversion with
  // its CRS in metres, x axis turned 90 degrees.
  IfcTestFile f("IFC4", "IFCCONVERSIONBASEDUNIT(#28,.LENGTHUNIT.,'FOOT',#29)", "((0.,0.,0.))", "((0.,0.,0.))");
  using R = IfcTestFile;
  ASSERT_EQ(f.Add("IFCDIMENSIONALEXPONENTS(1,0,0,0,0,0,0)"), 28);
  ASSERT_EQ(f.Add("IFCMEASUREWITHUNIT(IFCLENGTHMEASURE(0.3048),#30)"), 29);
  ASSERT_EQ(f.Add("IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)"), 30);
  const int crs = f.Add("IFCPROJECTEDCRS('EPSG:32633',$,$,$,$,$,#30)");
  f.Add("IFCMAPCONVERSION(" + R::R(f.context) + "," + R::R(crs) + ",500000.,4000000.,100.,0.,1.,$)");
  const int prof = f.Add("IFCCIRCLEPROFILEDEF(.AREA.,$,$,0.5)");
  const int solid = f.Add("IFCEXTRUDEDAREASOLID(" + R::R(prof) + ",$," + R::R(f.Add("IFCDIRECTION((0.,0.,1.))")) + ",10.)");
  const int pipe = f.Add("IFCPIPESEGMENT(" + f.Guid() + "," + R::R(f.owner) + ",'feet',$,$," +
                         R::R(f.Placement("((10.,0.,0.))", "(1.,0.,0.)", "(0.,0.,1.)")) + "," + R::R(f.Shape(R::R(solid))) +
                         ",$,.RIGIDSEGMENT.)");
  f.Contain(pipe);
  Result<DesignModel> m = Read(f.Text());
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->length_unit_m, 0.3048);
  ASSERT_EQ(m->components.size(), 1u);
  const DesignComponent& c = m->components[0];
  ExpectNear(c.start, {500000.0, 4000000.0 + 3.048, 100.0}, kGeoref, "map start");
  ExpectNear(c.end, {500000.0, 4000000.0 + 6.096, 100.0}, kGeoref, "map end");
  EXPECT_NEAR(c.section.radius, 0.1524, 1e-15);
  bool noted = false;
  for (const std::string& n : m->notes) noted = noted || n.find("IfcMapConversion") != std::string::npos;
  EXPECT_TRUE(noted);
}

// --- real exports (ASBUILT_REAL_DATA) ----------------------------------------

int ConnectedComponents(const DesignModel& m, bool ports_only) {
  std::vector<int> parent(m.components.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  const std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  for (const DesignConnection& c : m.connections)
    if (!ports_only || c.source == ConnectionSource::kPorts) parent[find(c.a)] = find(c.b);
  std::set<int> roots;
  for (size_t i = 0; i < parent.size(); ++i) roots.insert(find(static_cast<int>(i)));
  return static_cast<int>(roots.size());
}

TEST(IfcDesignReaderRealData, DdsCadHeatingIfc2x3HasTheReadmeCountsAndItsPortGraph) {
  ASBUILT_REQUIRE_REAL_DATA(path, "ifc2x3-dds-heating/Heizung_080729.Ifc");
  Result<Step21File> file = Step21File::Read(path.string());
  ASSERT_TRUE(file.ok()) << file.error().message;
  Result<DesignModel> m = ReadIfcDesign(*file);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->schema, "IFC2X3");
  std::map<std::string, int> types;
  size_t ports = 0;
  for (const DesignComponent& c : m->components) {
    ++types[c.ifc_type];
    ports += c.ports.size();
    EXPECT_EQ(c.kind == DesignKind::kPipeSegment || c.kind == DesignKind::kPipeFitting, true);
    EXPECT_NE(c.section.shape, SectionShape::kUnknown) << c.guid;
  }
  EXPECT_EQ(types["IFCFLOWSEGMENT"], 231);
  EXPECT_EQ(types["IFCFLOWFITTING"], 154);
  EXPECT_EQ(ports, 334u);
  // Every IfcRelConnectsPorts joins two pipe elements here: each is an edge, once.
  std::set<int64_t> rels;
  for (const DesignConnection& c : m->connections)
    if (c.source == ConnectionSource::kPorts) rels.insert(c.rel_step_id);
  EXPECT_EQ(rels.size(), 167u);
  EXPECT_EQ(file->IdsOfType("IFCRELCONNECTSPORTS").size(), 167u);
  const int port_components = ConnectedComponents(*m, true);
  const int all_components = ConnectedComponents(*m, false);
  RecordProperty("port_graph_components", port_components);
  RecordProperty("graph_components_with_geometry", all_components);
  // DDS-CAD's ports link fittings along the flow (162 segments have none):
  // the port graph alone is in many pieces; segment ends join most of them.
  EXPECT_LT(all_components, port_components);
}

TEST(IfcDesignReaderRealData, DdsCadElectricalIsNotPipes) {
  ASBUILT_REQUIRE_REAL_DATA(path, "ifc2x3-dds-heating/Elektro_080729.Ifc");
  Result<DesignModel> m = ReadIfcDesignFile(path.string());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(m.error().message.find("no pipe or duct components"), std::string::npos);
  EXPECT_NE(m.error().message.find("IFCCABLESEGMENTTYPE"), std::string::npos);
}

struct TricadCase {
  const char* file;
  int port_connections;
  int geometric;
  const char* note;
};

TEST(IfcDesignReaderRealData, TricadHeatExchangerVariantsFallBackToAdjacency) {
  ASBUILT_REQUIRE_REAL_DATA(dir_probe, "ifc4-tricad-heat-exchanger/B01_2_HeatExchanger_Pipes.ifc");
  const std::filesystem::path dir = dir_probe.parent_path();
  for (const TricadCase& t : {TricadCase{"B01_2_HeatExchanger_Pipes.ifc", 4, 0, "4 connections from IfcRelConnectsPorts"},
                              TricadCase{"B01_3_HeatExchanger_noPorts.ifc", 0, 4, "no IfcDistributionPort: 4 connections inferred"},
                              TricadCase{"B01_4_HeatExchanger_noConnection.ifc", 0, 4, "but no IfcRelConnectsPorts"},
                              TricadCase{"B01_5_HeatExchanger_mixConnection.ifc", 2, 2, "partial port connections: 2 more inferred from the ends of free ports"}}) {
    Result<DesignModel> m = ReadIfcDesignFile((dir / t.file).string());
    ASSERT_TRUE(m.ok()) << m.error().message;
    EXPECT_EQ(m->schema, "IFC4");
    EXPECT_EQ(m->length_unit_m, 0.001);
    int segments = 0, fittings = 0, by_ports = 0, by_geometry = 0;
    for (const DesignComponent& c : m->components) {
      segments += c.kind == DesignKind::kPipeSegment ? 1 : 0;
      fittings += c.kind == DesignKind::kPipeFitting ? 1 : 0;
      if (c.kind == DesignKind::kPipeSegment) {
        EXPECT_NEAR(c.section.radius, 0.03015, 1e-12) << t.file;  // DN50 profile radius 30.15 mm
        EXPECT_GT((c.end - c.start).norm(), 0.3) << t.file;
      }
    }
    for (const DesignConnection& c : m->connections) (c.source == ConnectionSource::kPorts ? by_ports : by_geometry)++;
    EXPECT_EQ(segments, 4) << t.file;
    EXPECT_EQ(fittings, 1) << t.file;
    EXPECT_EQ(by_ports, t.port_connections) << t.file;
    EXPECT_EQ(by_geometry, t.geometric) << t.file;
    EXPECT_EQ(ConnectedComponents(*m, false), 1) << t.file;  // every pipe on the heat exchanger
    std::string notes;
    for (const std::string& n : m->notes) notes += n + "\n";
    EXPECT_NE(notes.find(t.note), std::string::npos) << t.file << ": " << notes;
  }
}

}  // namespace
}  // namespace asbuilt::bim
