// Meaning errors of a scene file name the line and column of the value (or of the key of the
// member) beside its JSON pointer.

#include <covariant/scenes/scene_loader.h>
#include <covariant/util/input_error.h>

#include <gtest/gtest.h>
#include <string>

namespace covariant {
namespace {

std::string locationOfError(const std::string& text, const std::string& file = "s.json") {
  try {
    loadSceneFromString(text, file);
  } catch (const InputError& e) {
    return e.location();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

const std::string kHead = R"({"camera": {"eye": [0, 2, -6], "look_at": [0, 0, 0]},
  "meshes": {"box": {"shape": "cube"}},
  "instances": [
)";

TEST(SceneErrorLocation, NamesLineAndColumnOfTheBadValue) {
  EXPECT_EQ(locationOfError(kHead + R"(    {"mesh": "box"},
    {"mesh": "box", "transform": {"scale": [1, 0, 1]}}
  ]})"),
            "s.json:5:35: /instances/1/transform/scale");
}

TEST(SceneErrorLocation, ADuplicateKeyIsWhereItsSecondKeyIs) {
  EXPECT_EQ(locationOfError(kHead + R"(  {"mesh": "box",
     "mesh": "box"}]})"),
            "s.json:5:6: /instances/0/mesh");
  // An escaped quote inside the key does not end it early.
  EXPECT_EQ(locationOfError(R"({"a\"b": 1, "a\"b": 2})"), "s.json:1:13: /a\"b");
}

TEST(SceneErrorLocation, AMemberIsWhereItsKeyIs) {
  EXPECT_EQ(locationOfError(kHead + R"(  {"mesh": "box",
     "colour": 1}]})"),
            "s.json:5:6: /instances/0/colour");
}

TEST(SceneErrorLocation, ElementsAfterNumbersAndNestedArrays) {
  // A number's lexer reads one byte past it; the next element must still start at its own byte.
  EXPECT_EQ(
      locationOfError(R"({"camera": {"eye": [0,2,-6], "look_at": [0,0,0],"resolution": [64,0]}})"),
      "s.json:1:67: /camera/resolution/1");
  EXPECT_EQ(
      locationOfError(kHead +
                      R"({"mesh": "box", "transform": [{"translate": [1, 2, 3]}, {"spin": 1}]}]})"),
      "s.json:4:58: /instances/0/transform/1/spin");
}

TEST(SceneErrorLocation, EscapedKeysAndUtf8Columns) {
  EXPECT_EQ(locationOfError(R"({"camera": {"eye": [0, 2, -6], "look_at": [0, 0, 0]},
"materials": {"é/~": {"albedo": [2e9, 0, 0]}}})"),
            "s.json:2:34: /materials/\xc3\xa9~1~0/albedo/0");
}

TEST(SceneErrorLocation, AMissingMemberIsWhereItsObjectIs) {
  EXPECT_EQ(locationOfError(kHead + R"(  {"mesh": "box"},
  {"transform": {"scale": 2}}]})"),
            "s.json:5:3: /instances/1");
}

TEST(SceneErrorLocation, NamesTheNamedEntriesOnTheWay) {
  EXPECT_EQ(locationOfError(kHead + R"(  {"name": "car", "group": [{"group": [
      {"mesh": "box", "name": "wheel", "transform": {"scale": [1, 0, 1]}}]}]}]})"),
            "s.json:5:54: /instances/0/group/0/group/0/transform/scale \"car > wheel\"");
}

TEST(SceneErrorLocation, AStringSceneReadsString) {
  EXPECT_EQ(locationOfError(R"({"camera": {"eye": 1}})", ""), "<string>:1:13: /camera/eye");
}

TEST(SceneErrorLocation, SameKeysElsewhereDoNotMatch) {
  // "/meshes/box" is not "/instances/0/mesh" although both hold "box".
  EXPECT_EQ(locationOfError(kHead + R"(  {"mesh": "box", "material": "none"}]})"),
            "s.json:4:19: /instances/0/material");
}

}  // namespace
}  // namespace covariant
