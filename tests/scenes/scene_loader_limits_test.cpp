// LoadLimits::maxBytes: loading estimates what it will allocate (the parsed document, the
// instances, the meshes) and fails with ResourceError before allocating, at the place that
// crosses the limit.

#include <covariant/scenes/scene_loader.h>
#include <covariant/util/input_error.h>

#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace covariant {
namespace {

// 2000 leaves 30 groups deep (long pointers) and one sphere of about a million triangles.
std::string layeredScene() {
  std::string text = R"({"camera": {"eye": [0, 1, -5], "look_at": [0, 0, 0]},
    "meshes": {"s": {"shape": "sphere", "segments": [1024, 512]}}, "instances": )";
  for (int i = 0; i < 30; ++i) text += R"([{"group": )";
  text += "[";
  for (int i = 0; i < 2000; ++i) text += std::string(i ? "," : "") + R"({"mesh": "s"})";
  text += "]";
  for (int i = 0; i < 30; ++i) text += "}]";
  return text + "}";
}

// What loading says for a given limit: which stage refused, or "loaded".
std::string outcome(const std::string& text, std::uint64_t maxBytes) {
  LoadLimits limits;
  limits.maxBytes = maxBytes;
  try {
    loadSceneFromString(text, "layers.json", limits);
    return "loaded";
  } catch (const ResourceError& e) {
    const std::string what = e.what();
    if (what.find("layers.json: parsing needs about") == 0) return "document";
    if (what.find("layers.json: /instances: the 2000 leaf instances needs about") == 0)
      return "instances";
    if (what.find("layers.json: /meshes/s: building the meshes needs about") == 0) return "meshes";
    return "unexpected: " + what;
  }
}

// Raising the limit step by step passes the stages in the order loading reaches them, each
// refusing with its own message, until the scene loads.
TEST(SceneLoaderLimits, EachStageIsCheckedBeforeItAllocates) {
  const std::string text = layeredScene();
  std::vector<std::string> stages;
  for (double limit = 64e3; limit < 1e9 && (stages.empty() || stages.back() != "loaded");
       limit *= 1.25) {
    const std::string stage = outcome(text, static_cast<std::uint64_t>(limit));
    ASSERT_EQ(stage.rfind("unexpected", 0), std::string::npos) << stage;
    if (stages.empty() || stages.back() != stage) stages.push_back(stage);
  }
  EXPECT_EQ(stages, (std::vector<std::string>{"document", "instances", "meshes", "loaded"}));
}

// `count` instances in the root's list, each named with JSON's own brackets and quotes inside the
// string, which must not end the list for the estimate.
std::string longList(int count) {
  std::string text = R"({"camera": {"eye": [0, 1, -5], "look_at": [0, 0, 0]},
    "meshes": {"c": {"shape": "cube"}}, "instances": [)";
  for (int i = 0; i < count; ++i)
    text += std::string(i ? "," : "") + R"({"mesh": "c", "name": "n]}\"[)" + std::to_string(i) +
            R"(", "transform": [{"translate": [1, 2, 3]}, {"scale": [1, 2, 3]}]})";
  return text + "]}";
}

// The list is streamed, so parsing is charged its text and one element at a time, not a document
// of every element: 20,000 elements load within twice their text, where a document of them all
// (six containers, six members and eight strings each, about 1 KB) would need five times more.
TEST(SceneLoaderLimits, TheStreamedListIsChargedOneElementAtATime) {
  const std::string text = longList(20000);
  EXPECT_EQ(outcome(text, 2 * text.size() + 20000 * 200), "loaded");
  EXPECT_EQ(outcome(text, text.size()), "document") << "the text itself is charged";
}

// The element in hand is charged whole: one element holding every leaf needs its document.
TEST(SceneLoaderLimits, TheLargestElementIsCharged) {
  const std::string text = layeredScene();
  EXPECT_EQ(outcome(text, 2 * text.size()), "document");
}

TEST(SceneLoaderLimits, DefaultLimitsDoNotRefuseOrdinaryScenes) {
  EXPECT_EQ(outcome(layeredScene(), LoadLimits{}.maxBytes), "loaded");
}

}  // namespace
}  // namespace covariant
