#include "core/synth/truth_json.h"

#include <gtest/gtest.h>

#include "core/synth/pipe_rack_scene.h"
#include "core/synth/precast_yard_scene.h"
#include "tests/support/test_support.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

SceneTruth SampleTruth() {
  PipeRackOptions o;
  o.origin = Vector3d(500000.0, 4000000.0, 100.0);
  SceneTruth t = std::move(BuildPipeRack(o, 1)).value().Truth();
  const SceneTruth yard = std::move(BuildPrecastYard({}, 1)).value().Truth();
  for (const auto& obj : yard.objects) {  // add prisms with re-entrant corners too
    if (obj.type == ObjectType::kBentCap) t.objects.push_back(obj);
  }
  t.objects[3].point_count = 1234;
  t.acquisition = AcquisitionTruth{"tls", {Vector3d(500001.5, 4000002.25, 101.6)}, 0.002, 99, 3, 2};
  return t;
}

TEST(TruthJson, RoundTripsEveryField) {
  const SceneTruth t = SampleTruth();
  testing::TempDir dir;
  const std::string path = dir.File("truth.json");
  ASSERT_TRUE(WriteTruthJson(t, path).ok());
  auto back = ReadTruthJson(path);
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_EQ(back->scene, t.scene);
  EXPECT_EQ(back->seed, t.seed);
  EXPECT_EQ(back->origin, t.origin);
  ASSERT_TRUE(back->acquisition);
  EXPECT_EQ(back->acquisition->positions, t.acquisition->positions);
  EXPECT_EQ(back->acquisition->mixed_pixel_points, 2u);
  ASSERT_EQ(back->objects.size(), t.objects.size());
  bool saw[6] = {};
  for (size_t i = 0; i < t.objects.size(); ++i) {
    const ObjectTruth &a = t.objects[i], &b = back->objects[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.type, b.type);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.line, b.line);
    EXPECT_EQ(a.point_count, b.point_count);
    EXPECT_EQ(a.connected_to, b.connected_to);
    EXPECT_EQ(a.bounds.min, b.bounds.min);  // doubles survive bit for bit
    ASSERT_EQ(a.faces.size(), b.faces.size());
    for (size_t f = 0; f < a.faces.size(); ++f) {
      EXPECT_EQ(a.faces[f].normal, b.faces[f].normal);
      EXPECT_EQ(a.faces[f].d, b.faces[f].d);
      EXPECT_EQ(a.faces[f].on_ground, b.faces[f].on_ground);
      EXPECT_EQ(a.faces[f].vertices, b.faces[f].vertices);
    }
    ASSERT_EQ(a.corners.size(), b.corners.size());
    for (size_t c = 0; c < a.corners.size(); ++c) {
      EXPECT_EQ(a.corners[c].faces, b.corners[c].faces);
      EXPECT_EQ(a.corners[c].position, b.corners[c].position);
      EXPECT_EQ(a.corners[c].reentrant, b.corners[c].reentrant);
    }
    ASSERT_EQ(a.edges.size(), b.edges.size());
    ASSERT_EQ(a.cylinder.has_value(), b.cylinder.has_value());
    if (a.cylinder) {
      saw[0] = true;
      EXPECT_EQ(a.cylinder->axis_point, b.cylinder->axis_point);
      EXPECT_EQ(a.cylinder->radius, b.cylinder->radius);
      EXPECT_EQ(a.cylinder->nominal, b.cylinder->nominal);
    }
    ASSERT_EQ(a.elbow.has_value(), b.elbow.has_value());
    if (a.elbow) {
      saw[1] = true;
      EXPECT_EQ(a.elbow->centre, b.elbow->centre);
      EXPECT_EQ(a.elbow->plane_normal, b.elbow->plane_normal);
      EXPECT_EQ(a.elbow->bend_radius, b.elbow->bend_radius);
    }
    ASSERT_EQ(a.tee.has_value(), b.tee.has_value());
    if (a.tee) {
      saw[2] = true;
      EXPECT_EQ(a.tee->branch.direction, b.tee->branch.direction);
    }
    ASSERT_EQ(a.reducer.has_value(), b.reducer.has_value());
    if (a.reducer) {
      saw[3] = true;
      EXPECT_EQ(a.reducer->radius_end, b.reducer->radius_end);
      EXPECT_EQ(a.reducer->nominal_end, b.reducer->nominal_end);
    }
    ASSERT_EQ(a.flange.has_value(), b.flange.has_value());
    if (a.flange) {
      saw[4] = true;
      EXPECT_EQ(a.flange->hub_radius, b.flange->hub_radius);
    }
    ASSERT_EQ(a.prism.has_value(), b.prism.has_value());
    if (a.prism) {
      saw[5] = true;
      EXPECT_EQ(a.prism->section, b.prism->section);
      EXPECT_EQ(a.prism->u_axis, b.prism->u_axis);
    }
  }
  for (bool s : saw) EXPECT_TRUE(s);
}

TEST(TruthJson, SyntaxErrorsNameTheByte) {
  auto r = ParseTruthJson("{\"schema\": \"asbuilt.synth.truth\",, }", "t.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(r.error().message.find("t.json: byte 34"), std::string::npos) << r.error().message;
  r = ParseTruthJson(TruthToJson(SampleTruth()).substr(0, 500), "cut.json");  // truncated
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("cut.json: byte"), std::string::npos);
}

TEST(TruthJson, SchemaErrorsNameTheMember) {
  std::string text = TruthToJson(SampleTruth());
  const std::string needle = "\"radius\": ";
  const size_t at = text.find(needle);
  ASSERT_NE(at, std::string::npos);
  const size_t value = at + needle.size();
  text.replace(value, text.find(',', value) - value, "\"x\"");
  auto r = ParseTruthJson(text, "t.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(r.error().message.find(".cylinder.radius: expected a number"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("objects["), std::string::npos);

  r = ParseTruthJson(R"({"schema": "something.else", "version": 1})", "t.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("schema"), std::string::npos);
  r = ParseTruthJson(R"({"schema": "asbuilt.synth.truth", "version": 99})", "t.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("version 99"), std::string::npos);
  r = ParseTruthJson(R"({"schema": "asbuilt.synth.truth", "version": 1, "scene": "x"})", "t.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("seed: missing"), std::string::npos) << r.error().message;
  r = ParseTruthJson("[]", "t.json");
  ASSERT_FALSE(r.ok());
}

TEST(TruthJson, MissingFileIsNotFound) {
  testing::TempDir dir;
  auto r = ReadTruthJson(dir.File("absent.json"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound);
  EXPECT_NE(r.error().message.find("absent.json"), std::string::npos);
  EXPECT_FALSE(WriteTruthJson(SampleTruth(), dir.File("no/such/dir/t.json")).ok());
}

}  // namespace
}  // namespace asbuilt::synth
