// Colour from glTF files: COLOR_0 vertex colours (FLOAT, normalized UNSIGNED_BYTE and
// UNSIGNED_SHORT; VEC3 or VEC4, alpha dropped) become the mesh's vertex colours, which multiply
// baseColorFactor at the hit; emissiveFactor times KHR_materials_emissive_strength becomes the
// material's emission. Integer colours that are not normalized and counts that differ from
// POSITION are refused at their pointer.

#include <covariant/scenes/gltf_loader.h>
#include <covariant/util/input_error.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "gltf_writer.h"
#include "scratch_folder.h"

namespace covariant {
namespace {

using nlohmann::json;
using test::GltfWriter;

const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

// One triangle whose COLOR_0 is accessor `color` of `w`, with a red-ish material.
std::string writeColoured(const test::ScratchFolder& dir, const std::string& name, GltfWriter& w,
                          int color) {
  const int material = w.addMaterial({0.5f, 1.f, 1.f, 1.f});
  json primitive = w.primitive(kTriangle, {}, {}, material);
  primitive["attributes"]["COLOR_0"] = color;
  w.addMesh({primitive});
  w.addNode({{"mesh", 0}});
  w.setScene({0});
  return dir.write(name, w.gltf()).string();
}

template <typename T>
int addColorAccessor(GltfWriter& w, const std::vector<T>& values, int componentType,
                     const char* type) {
  const int accessor = w.addAccessor(w.addView(test::bytesOf(values)), componentType,
                                     values.size() / (std::string(type) == "VEC4" ? 4 : 3), type);
  if (componentType != test::kFloat) w.doc["accessors"][accessor]["normalized"] = true;
  return accessor;
}

void expectColors(const GltfImport& imported, const std::vector<glm::vec3>& expected) {
  const TriangleMesh& mesh = imported.prototypes.at(0).mesh;
  ASSERT_EQ(mesh.colors.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(mesh.colors[i][c], expected[i][c]) << i;
  EXPECT_EQ(imported.materials.at(0).albedo, glm::dvec3(0.5, 1.0, 1.0));
}

TEST(GltfColors, VertexColoursInEveryAllowedEncoding) {
  test::ScratchFolder dir("gltf_colors");
  {
    GltfWriter w;
    const int color =
        addColorAccessor<float>(w, {1, 0, 0, 0, 0.5f, 0, 0, 0, 0.25f}, test::kFloat, "VEC3");
    expectColors(importGltf(writeColoured(dir, "float.gltf", w, color)),
                 {{1, 0, 0}, {0, 0.5f, 0}, {0, 0, 0.25f}});
  }
  {
    GltfWriter w;
    const int color = addColorAccessor<std::uint8_t>(w, {255, 0, 51, 128, 0, 255, 0, 7, 1, 2, 3, 4},
                                                     test::kUnsignedByte, "VEC4");
    expectColors(importGltf(writeColoured(dir, "ubyte.gltf", w, color)),
                 {{1, 0, 0.2f}, {0, 1, 0}, {1 / 255.f, 2 / 255.f, 3 / 255.f}});
  }
  {
    GltfWriter w;
    const int color = addColorAccessor<std::uint16_t>(
        w, {65535, 0, 0, 65535, 0, 65535, 0, 0, 0, 0, 13107, 1}, test::kUnsignedShort, "VEC4");
    expectColors(importGltf(writeColoured(dir, "ushort.gltf", w, color)),
                 {{1, 0, 0}, {0, 1, 0}, {0, 0, 0.2f}});
  }
}

TEST(GltfColors, BadVertexColoursAreRefusedAtThePointer) {
  test::ScratchFolder dir("gltf_colors_bad");
  {
    GltfWriter w;
    const int color = addColorAccessor<std::uint8_t>(w, {255, 0, 0, 0, 255, 0, 0, 0, 255},
                                                     test::kUnsignedByte, "VEC3");
    w.doc["accessors"][color].erase("normalized");
    const std::string path = writeColoured(dir, "plain.gltf", w, color);
    try {
      importGltf(path);
      ADD_FAILURE() << "integer colours that are not normalized loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.location(), path + ": /accessors/" + std::to_string(color) + "/normalized");
    }
  }
  {
    GltfWriter w;
    const int color = addColorAccessor<float>(w, {1, 0, 0, 0, 1, 0}, test::kFloat, "VEC3");
    const std::string path = writeColoured(dir, "short.gltf", w, color);
    try {
      importGltf(path);
      ADD_FAILURE() << "two colours for three vertices loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.location(), path + ": /meshes/0/primitives/0/attributes/COLOR_0");
      EXPECT_NE(std::string(e.what()).find("COLOR_0 has 2 entries but POSITION has 3"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(GltfColors, EmissiveFactorTimesEmissiveStrength) {
  test::ScratchFolder dir("gltf_emissive");
  GltfWriter w;
  const int material = w.addMaterial({1.f, 1.f, 1.f, 1.f});
  w.doc["materials"][material]["emissiveFactor"] = {0.5, 0.25, 0};
  w.doc["materials"][material]["extensions"]["KHR_materials_emissive_strength"] = {
      {"emissiveStrength", 4.0}};
  w.doc["extensionsUsed"] = {"KHR_materials_emissive_strength"};
  w.addMesh({w.primitive(kTriangle, {}, {}, material)});
  w.addNode({{"mesh", 0}});
  w.setScene({0});
  const GltfImport imported = importGltf(dir.write("emissive.gltf", w.gltf()).string());
  EXPECT_EQ(imported.materials.at(0).emission, glm::dvec3(2.0, 1.0, 0.0));
  EXPECT_TRUE(imported.notes.empty()) << "the importer reads KHR_materials_emissive_strength";
}

}  // namespace
}  // namespace covariant
