// covariant info: the bounds and camera, --instances (one row per instance) and --json.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "cli_runner.h"

namespace covariant {
namespace {

using test::runCli;
using test::ScratchFolder;
using test::slurp;

const char* kNamedScene = R"({
  "camera": {"eye": [0, 1, -5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 30,
             "resolution": [40, 30]},
  "meshes": {"box": {"shape": "cube"}, "ball": {"shape": "sphere"}},
  "instances": [
    {"mesh": "box", "name": "mirror box", "transform": {"scale": [-2, 1, 1]}},
    {"name": "frame", "transform": {"translate": [10, 0, 0]}, "group": [
      {"mesh": "ball", "transform": {"shear": {"xy": 1}}},
      {"mesh": "box", "name": "corner"}]}
  ]})";

TEST(InfoCli, InstancesTableHasOneRowPerInstanceWithItsName) {
  ScratchFolder scratch("info_instances");
  const auto scene = scratch.write("s.json", kNamedScene);
  const auto r = runCli("info --instances '" + scene.string() + "'", scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("bounds min            [-2, -1, -1]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bounds max            [12, 1, 1]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("camera eye            [0, 1, -5]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("camera fov_y_deg      30"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("camera resolution     40x30"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("instance  mesh"), std::string::npos) << r.out;
  const std::regex row0(R"(\n0 +box +anisotropic +yes +-2 +2  /instances/0 "mirror box"\n)");
  const std::regex row1(
      R"(\n1 +ball +anisotropic +no +1 +2\.61803  /instances/1/group/0 "frame"\n)");
  const std::regex row2(R"(\n2 +box +rigid +no +1 +1  /instances/1/group/1 "frame > corner"\n)");
  EXPECT_TRUE(std::regex_search(r.out, row0)) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, row1)) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, row2)) << r.out;
}

TEST(InfoCli, WithoutInstancesNoTable) {
  ScratchFolder scratch("info_no_table");
  const auto scene = scratch.write("s.json", kNamedScene);
  const auto r = runCli("info '" + scene.string() + "'", scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("instance  mesh"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bounds min"), std::string::npos) << r.out;
}

TEST(InfoCli, JsonHoldsTheSame) {
  ScratchFolder scratch("info_json");
  const auto scene = scratch.write("s.json", kNamedScene);
  const auto report = scratch.path / "info.json";
  const auto r = runCli(
      "info --instances --json '" + report.string() + "' '" + scene.string() + "'", scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(slurp(report));
  EXPECT_EQ(json["instances"], 3);
  EXPECT_EQ(json["anisotropic"], 2);
  EXPECT_EQ(json["bounds"]["min"], nlohmann::json({-2.0, -1.0, -1.0}));
  EXPECT_EQ(json["bounds"]["max"], nlohmann::json({12.0, 1.0, 1.0}));
  EXPECT_EQ(json["camera"]["eye"], nlohmann::json({0.0, 1.0, -5.0}));
  EXPECT_EQ(json["camera"]["fov_y_deg"], 30.0);
  EXPECT_EQ(json["camera"]["resolution"], nlohmann::json({40, 30}));
  const auto& rows = json["instance_list"];
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0]["name"], "mirror box");
  EXPECT_EQ(rows[0]["mirror"], true);
  EXPECT_EQ(rows[0]["determinant"], -2.0);
  EXPECT_EQ(rows[1]["pointer"], "/instances/1/group/0");
  EXPECT_EQ(rows[1]["mesh"], "ball");
  EXPECT_EQ(rows[1]["class"], "anisotropic");
  EXPECT_NEAR(rows[1]["condition_number"].get<double>(), 2.6180339887, 1e-9);
  EXPECT_EQ(rows[2]["name"], "frame > corner");
  EXPECT_EQ(rows[2]["class"], "rigid");
}

TEST(InfoCli, JsonToStdoutLeavesTheTextOnStderr) {
  ScratchFolder scratch("info_json_stdout");
  const auto scene = scratch.write("s.json", kNamedScene);
  const auto r = runCli("info --json - '" + scene.string() + "'", scratch.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);  // stdout is the JSON alone
  EXPECT_EQ(json["prototypes"], 2);
  EXPECT_FALSE(json.contains("instance_list"));
  EXPECT_NE(r.err.find("bounds min"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace covariant
