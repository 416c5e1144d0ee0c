// The instance list is streamed (parsed element by element, never held whole): the scene is the
// same wherever "instances" is written in the file, and errors inside a streamed element keep
// their FILE:LINE:COL, pointer and entry names.

#include <covariant/scenes/scene_loader.h>
#include <covariant/util/input_error.h>

#include <gtest/gtest.h>
#include <string>

namespace covariant {
namespace {

const std::string kCamera = R"("camera": {"eye": [0, 2, -6], "look_at": [0, 0, 0]})";
const std::string kMeshes = R"("meshes": {"box": {"shape": "cube"}, "ball": {"shape": "sphere"}})";
const std::string kMaterials = R"("materials": {"red": {"albedo": [0.8, 0.1, 0.1]}})";

// `count` entries in turn a box, a red ball, and a named group of a box and a ball.
std::string instanceList(int count) {
  std::string list = R"("instances": [)";
  for (int i = 0; i < count; ++i) {
    const std::string t = R"("transform": [{"translate": [)" + std::to_string(i) +
                          R"(, 0, 0]}, {"scale": [1, 0.5, 2]}])";
    if (i % 3 == 0) list += R"({"mesh": "box", )" + t + "}";
    if (i % 3 == 1) list += R"({"mesh": "ball", "material": "red", )" + t + "}";
    if (i % 3 == 2)
      list += R"({"name": "pair", "group": [{"mesh": "box"}, {"mesh": "ball"}], )" + t + "}";
    list += i + 1 < count ? ",\n" : "]";
  }
  return list;
}

std::string errorOf(const std::string& text) {
  try {
    loadSceneFromString(text, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST(SceneLoaderStreaming, InstancesBeforeTheirMeshesLoadTheSame) {
  const std::string list = instanceList(300);
  const Scene after = loadSceneFromString(
      "{" + kCamera + ", " + kMeshes + ", " + kMaterials + ", " + list + "}", "s.json");
  const Scene before = loadSceneFromString(
      "{" + list + ", " + kMaterials + ", " + kMeshes + ", " + kCamera + "}", "s.json");
  ASSERT_EQ(after.instances.size(), 400u);
  ASSERT_EQ(before.instances.size(), after.instances.size());
  for (std::size_t i = 0; i < after.instances.size(); ++i) {
    const Instance &a = after.instances[i], &b = before.instances[i];
    EXPECT_EQ(a.prototype, b.prototype) << i;
    EXPECT_EQ(after.materials[a.material].name, before.materials[b.material].name) << i;
    EXPECT_EQ(a.worldFromObject.A, b.worldFromObject.A) << i;
    EXPECT_EQ(a.worldFromObject.t, b.worldFromObject.t) << i;
    EXPECT_EQ(after.pointerOf(i), before.pointerOf(i)) << i;
    EXPECT_EQ(after.nameOf(i), before.nameOf(i)) << i;
  }
  EXPECT_EQ(after.pointerOf(399), "/instances/299/group/1");
  EXPECT_EQ(after.nameOf(399), "pair");
}

TEST(SceneLoaderStreaming, AnErrorDeepInTheListKeepsItsPlaceAndNames) {
  std::string list = instanceList(300);
  const std::size_t at = list.find(R"({"mesh": "ball"}], "transform": [{"translate": [200)");
  ASSERT_NE(at, std::string::npos);
  list.replace(at, 16, R"({"mesh": "bal"})");
  const std::string text = "{" + kCamera + ", " + kMeshes + ", " + kMaterials + ", " + list + "}";
  EXPECT_EQ(errorOf(text),
            "s.json:201:46: /instances/200/group/1/mesh \"pair\": unknown mesh \"bal\" (did you "
            "mean \"ball\"? known: box, ball)");
}

TEST(SceneLoaderStreaming, ADuplicateKeyInTheListIsFoundWhileParsing) {
  std::string list = instanceList(50);
  const std::size_t at = list.find(R"({"mesh": "box", "transform": [{"translate": [48)");
  ASSERT_NE(at, std::string::npos);
  list.insert(at + 1, R"("mesh": "ball", )");
  const std::string text = "{" + kMeshes + ", " + list + ", " + kCamera + "}";
  EXPECT_EQ(errorOf(text).substr(0, 30), "s.json:49:18: /instances/48/me");
}

}  // namespace
}  // namespace covariant
