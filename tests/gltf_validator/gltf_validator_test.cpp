// The Khronos glTF-Validator as the oracle of the glTF importer. Over the corpus's glTF files and
// files generated here (valid ones, and valid ones broken one property at a time), it checks that
// every file the validator finds free of errors loads, and that every file with a type, index,
// reference or bounds error is refused with an InputError at a JSON pointer the validator names.
// Other findings (data quality such as non-unit normals, node loops, non-TRS matrices) may load:
// the importer handles some of them itself.

#include <covariant/scenes/gltf_loader.h>
#include <covariant/util/input_error.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "scenes/gltf_writer.h"
#include "scratch_folder.h"

namespace covariant::oracle {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// Findings about types, indices, references and bounds: the importer must refuse these.
const std::set<std::string> kRefused = {"TYPE_MISMATCH",
                                        "ARRAY_TYPE_MISMATCH",
                                        "ARRAY_LENGTH_NOT_IN_LIST",
                                        "INVALID_INDEX",
                                        "UNRESOLVED_REFERENCE",
                                        "VALUE_NOT_IN_RANGE",
                                        "VALUE_NOT_IN_LIST",
                                        "VALUE_MULTIPLE_OF",
                                        "UNDEFINED_PROPERTY",
                                        "EMPTY_ENTITY",
                                        "DUPLICATE_ELEMENTS",
                                        "INVALID_GL_VALUE",
                                        "ACCESSOR_TOO_LONG",
                                        "BUFFER_VIEW_TOO_LONG",
                                        "ACCESSOR_INDEX_OOB",
                                        "ACCESSOR_SPARSE_INDEX_OOB",
                                        "ACCESSOR_NORMALIZED_INVALID",
                                        "CAMERA_XMAG_YMAG_ZERO",
                                        "CAMERA_ZFAR_LEQUAL_ZNEAR"};

// Enum values outside the schema's list are a warning to the validator (the schema leaves room
// for extensions to add values) and an error to the importer.
bool isError(const Json& issue) {
  return issue.at("severity") == 0 || issue.at("code") == "VALUE_NOT_IN_LIST";
}

// Files with an error the importer accepts, each for a reason the validator does not know.
const std::map<std::string, std::string> kAcceptedBeyondValidator = {
    {"gltf_texture_basisu.gltf",
     "image/ktx2 is the mimeType KHR_texture_basisu adds; this glTF-Validator does not know the "
     "extension (UNSUPPORTED_EXTENSION) and calls the value not in the list"}};

// Error-free files the importer refuses anyway, each for a reason beyond the schema.
const std::map<std::string, std::string> kRefusedBeyondSchema = {
    {"gltf_scale_overflow.gltf",
     "nested scales of 1e200 overflow double precision: the renderer's own transform limit"},
    {"gltf_extension_required_draco.gltf",
     "requires Draco mesh compression, which the importer does not decode"},
    {"gltf_image_huge.gltf",
     "a 100000x100000 PNG header (a decompression bomb): beyond the importer's pixel limit"},
    {"gltf_image_not_png.gltf",
     "the image is neither PNG nor JPEG: the validator only warns that it cannot recognise it"}};

// A 1x1 PNG.
const char* const kPng =
    "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+"
    "M9QDwADhgGAWjR9awAAAABJRU5ErkJggg==";

// A cube with texture coordinates and a material that uses every texture slot.
test::GltfWriter texturedCube() {
  test::GltfWriter w;
  const test::CubeData cube = test::cubeData();
  std::vector<glm::vec2> uv;
  for (std::size_t i = 0; i < cube.positions.size(); ++i)
    uv.emplace_back(float(i % 2), float(i / 2 % 2));
  Json primitive = w.primitive(cube.positions, cube.indices, cube.normals, 0);
  primitive["attributes"]["TEXCOORD_0"] = w.addVec2(uv);
  const Json texture = {{"index", 0}};
  w.push("materials", {{"name", "painted"},
                       {"pbrMetallicRoughness",
                        {{"baseColorFactor", {1, 0.5, 0.25, 1}},
                         {"baseColorTexture", texture},
                         {"metallicFactor", 0},
                         {"roughnessFactor", 1}}},
                       {"normalTexture", {{"index", 0}, {"scale", 1}}},
                       {"emissiveTexture", texture},
                       {"emissiveFactor", {0.1, 0, 0}},
                       {"alphaMode", "OPAQUE"},
                       {"doubleSided", false}});
  w.push("samplers",
         {{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 10497}, {"wrapT", 33071}});
  w.push("images", {{"uri", kPng}, {"mimeType", "image/png"}});
  w.push("textures", {{"sampler", 0}, {"source", 0}});
  w.addMesh({primitive}, "cube");
  w.push("cameras", {{"type", "perspective"},
                     {"perspective", {{"yfov", 0.8}, {"znear", 0.1}, {"aspectRatio", 1.5}}}});
  w.addNode({{"mesh", 0},
             {"name", "box"},
             {"translation", {0, 0, -5}},
             {"rotation", {0, 0, 0, 1}},
             {"scale", {1, 2, 1}}});
  w.addNode({{"camera", 0}, {"children", {0}}});
  w.setScene({1});
  return w;
}

// One property broken per file: the violations real files have.
const std::vector<std::pair<std::string, std::function<void(Json&)>>>& brokenCubes() {
  static const std::vector<std::pair<std::string, std::function<void(Json&)>>> cases = {
      {"name_number", [](Json& d) { d["nodes"][0]["name"] = 5; }},
      {"normal_scale_string", [](Json& d) { d["materials"][0]["normalTexture"]["scale"] = "1"; }},
      {"texture_index_negative",
       [](Json& d) {
         d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = -1;
       }},
      {"texture_index_missing", [](Json& d) { d["materials"][0]["emissiveTexture"]["index"] = 3; }},
      {"texcoord_fraction",
       [](Json& d) {
         d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 0.5;
       }},
      {"metallic_string",
       [](Json& d) { d["materials"][0]["pbrMetallicRoughness"]["metallicFactor"] = "0"; }},
      {"emissive_above_one", [](Json& d) { d["materials"][0]["emissiveFactor"][0] = 2; }},
      {"alpha_mode_unknown", [](Json& d) { d["materials"][0]["alphaMode"] = "GLASS"; }},
      {"double_sided_number", [](Json& d) { d["materials"][0]["doubleSided"] = 1; }},
      {"sampler_wrap_unknown", [](Json& d) { d["samplers"][0]["wrapS"] = 1234; }},
      {"sampler_filter_unknown", [](Json& d) { d["samplers"][0]["magFilter"] = 9987; }},
      {"texture_sampler_missing", [](Json& d) { d["textures"][0]["sampler"] = 4; }},
      {"image_mime_unknown", [](Json& d) { d["images"][0]["mimeType"] = "image/gif"; }},
      {"mode_out_of_range", [](Json& d) { d["meshes"][0]["primitives"][0]["mode"] = 9; }},
      {"mesh_name_array", [](Json& d) { d["meshes"][0]["name"] = Json::array({"cube"}); }},
      {"rotation_three",
       [](Json& d) {
         d["nodes"][0]["rotation"] = {0, 0, 0};
       }},
      {"scale_string_element", [](Json& d) { d["nodes"][0]["scale"][1] = "2"; }},
      {"children_negative", [](Json& d) { d["nodes"][1]["children"][0] = -1; }},
      {"children_empty", [](Json& d) { d["nodes"][1]["children"] = Json::array(); }},
      {"scene_node_twice",
       [](Json& d) {
         d["scenes"][0]["nodes"] = {1, 1};
       }},
      {"accessor_count_zero", [](Json& d) { d["accessors"][0]["count"] = 0; }},
      {"accessor_type_unknown", [](Json& d) { d["accessors"][2]["type"] = "VEC5"; }},
      {"accessor_normalized_string", [](Json& d) { d["accessors"][2]["normalized"] = "no"; }},
      {"accessor_component_missing", [](Json& d) { d["accessors"][1].erase("componentType"); }},
      {"view_stride_odd", [](Json& d) { d["bufferViews"][0]["byteStride"] = 14; }},
      {"camera_type_unknown", [](Json& d) { d["cameras"][0]["type"] = "fisheye"; }},
      {"camera_znear_zero", [](Json& d) { d["cameras"][0]["perspective"]["znear"] = 0; }},
      {"camera_zfar_before_znear", [](Json& d) { d["cameras"][0]["perspective"]["zfar"] = 0.05; }},
      {"camera_orthographic_xmag_zero",
       [](Json& d) {
         d["cameras"].push_back(
             {{"type", "orthographic"},
              {"orthographic", {{"xmag", 0}, {"ymag", 1}, {"zfar", 10}, {"znear", 0.1}}}});
       }},
      {"accessor_normalized_float", [](Json& d) { d["accessors"][0]["normalized"] = true; }},
      {"asset_version_number", [](Json& d) { d["asset"]["version"] = 2; }},
      {"extensions_used_number", [](Json& d) { d["extensionsUsed"] = {5}; }},
      {"texture_transform_offset_short",
       [](Json& d) {
         d["extensionsUsed"] = {"KHR_texture_transform"};
         d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
             {"KHR_texture_transform", {{"offset", {0.5}}}}};
       }},
      {"light_color_above_one",
       [](Json& d) {
         d["extensionsUsed"] = {"KHR_lights_punctual"};
         d["extensions"]["KHR_lights_punctual"]["lights"] = {
             {{"type", "point"}, {"color", {1, 2, 1}}}};
       }},
  };
  return cases;
}

struct GeneratedFiles {
  std::vector<fs::path> valid, broken;
};

GeneratedFiles writeGeneratedFiles(const test::ScratchFolder& folder) {
  GeneratedFiles files;
  const test::GltfWriter cube = texturedCube();
  files.valid.push_back(folder.write("cube.gltf", cube.gltf()));
  files.valid.push_back(folder.write("cube.glb", cube.glb()));
  folder.write("cube.bin", cube.bin);
  files.valid.push_back(
      folder.write("cube_external.gltf", cube.gltfWithExternalBuffer("cube.bin")));
  Json unknownExtension = Json::parse(cube.gltf());
  unknownExtension["extensionsUsed"] = {"EXT_unknown_to_covariant"};
  unknownExtension["nodes"][0]["extensions"] = {{"EXT_unknown_to_covariant", {{"level", 3}}}};
  files.valid.push_back(folder.write("cube_unknown_extension.gltf", unknownExtension.dump()));
  for (const auto& [name, breakIt] : brokenCubes()) {
    Json document = Json::parse(cube.gltf());
    breakIt(document);
    files.broken.push_back(folder.write("broken_" + name + ".gltf", document.dump(1)));
  }
  return files;
}

// Every primitive mode, indexed and not; points and lines share a file with a triangle.
std::vector<fs::path> writeModeFiles(const test::ScratchFolder& folder) {
  const std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 0, 0}};
  std::vector<fs::path> files;
  for (int mode = 0; mode <= 6; ++mode)
    for (const bool indexed : {false, true}) {
      test::GltfWriter w;
      std::vector<Json> primitives = {
          w.primitive(positions, indexed ? std::vector<std::uint16_t>{0, 1, 2, 3, 4}
                                         : std::vector<std::uint16_t>{})};
      primitives[0]["mode"] = mode;
      if (mode < 4) primitives.push_back(w.primitive({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}, {}));
      w.addMesh(primitives);
      w.addNode({{"mesh", 0}});
      w.setScene({0});
      files.push_back(folder.write(
          "mode" + std::to_string(mode) + (indexed ? "_indexed" : "") + ".gltf", w.gltf()));
    }
  return files;
}

std::vector<fs::path> corpusFiles() {
  std::vector<fs::path> files;
  for (const auto& entry :
       fs::directory_iterator(fs::path(COVARIANT_SOURCE_DIR) / "tests/corpus")) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".gltf" || ext == ".glb") files.push_back(entry.path());
  }
  return files;
}

// file -> the validator's issues, from one run of tests/gltf_validator/validate.mjs.
std::map<std::string, Json> validate(const std::vector<fs::path>& files, const fs::path& report) {
  std::string command = std::string("'") + COVARIANT_NODE + "' '" + COVARIANT_SOURCE_DIR +
                        "/tests/gltf_validator/validate.mjs'";
  for (const fs::path& file : files) command += " '" + file.string() + "'";
  command += " > '" + report.string() + "'";
  if (std::system(command.c_str()) != 0)
    ADD_FAILURE() << "glTF-Validator failed: " << command
                  << " (is it installed? scripts/install-deps --gltf-validator)";
  std::map<std::string, Json> issues;
  std::ifstream in(report);
  for (const Json& entry : Json::parse(in, nullptr, false))
    issues[entry.at("file").get<std::string>()] = entry.at("issues");
  return issues;
}

class ValidatorOracle : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new test::ScratchFolder("gltf_validator");
    generated_ = writeGeneratedFiles(*folder_);
    files_ = corpusFiles();
    for (const auto* list : {&generated_.valid, &generated_.broken})
      files_.insert(files_.end(), list->begin(), list->end());
    const std::vector<fs::path> modes = writeModeFiles(*folder_);
    files_.insert(files_.end(), modes.begin(), modes.end());
    issues_ = validate(files_, folder_->path / "report.json");
  }
  static void TearDownTestSuite() { delete folder_; }

  static const Json& issuesOf(const fs::path& file) { return issues_.at(file.string()); }

  static bool errorFree(const fs::path& file) {
    for (const Json& issue : issuesOf(file))
      if (isError(issue)) return false;
    return true;
  }

  static bool mustRefuse(const fs::path& file) {
    if (kAcceptedBeyondValidator.count(file.filename().string())) return false;
    for (const Json& issue : issuesOf(file))
      if (isError(issue) && kRefused.count(issue.at("code").get<std::string>())) return true;
    return false;
  }

  static std::set<std::string> errorPointers(const fs::path& file) {
    std::set<std::string> pointers;
    for (const Json& issue : issuesOf(file))
      if (isError(issue)) pointers.insert(issue.at("pointer").get<std::string>());
    return pointers;
  }

  static inline test::ScratchFolder* folder_ = nullptr;
  static inline GeneratedFiles generated_;
  static inline std::vector<fs::path> files_;
  static inline std::map<std::string, Json> issues_;
};

TEST_F(ValidatorOracle, ValidatesEveryFile) {
  ASSERT_EQ(issues_.size(), files_.size());
  for (const fs::path& file : generated_.valid)
    EXPECT_TRUE(errorFree(file)) << file << " is meant to be valid: " << issuesOf(file).dump();
  for (const fs::path& file : generated_.broken)
    EXPECT_TRUE(mustRefuse(file)) << file
                                  << " is meant to break the schema: " << issuesOf(file).dump();
}

TEST_F(ValidatorOracle, ErrorFreeFilesLoad) {
  int loaded = 0;
  for (const fs::path& file : files_) {
    if (!errorFree(file) || kRefusedBeyondSchema.count(file.filename().string())) continue;
    try {
      importGltf(file.string());
      ++loaded;
    } catch (const std::exception& e) {
      ADD_FAILURE() << file << " is free of errors but does not load: " << e.what();
    }
  }
  EXPECT_GE(loaded, 18);
}

TEST_F(ValidatorOracle, FilesWithSchemaErrorsAreRefusedAtTheirPointer) {
  int refused = 0;
  for (const fs::path& file : files_) {
    if (!mustRefuse(file)) continue;
    const std::set<std::string> pointers = errorPointers(file);
    try {
      importGltf(file.string());
      ADD_FAILURE() << file << " loads despite " << issuesOf(file).dump();
    } catch (const InputError& e) {
      const std::string prefix = file.string() + ": ";
      const std::string pointer =
          e.location().rfind(prefix, 0) == 0 ? e.location().substr(prefix.size()) : "";
      EXPECT_TRUE(pointers.count(pointer))
          << file << " is refused at \"" << e.location() << "\" (" << e.what()
          << "); the validator names " << issuesOf(file).dump();
      ++refused;
    }
  }
  EXPECT_GE(refused, int(brokenCubes().size()));
}

}  // namespace
}  // namespace covariant::oracle
