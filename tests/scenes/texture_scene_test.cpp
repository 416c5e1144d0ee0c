// Textures in scene files: a material's "albedo_texture" (an image file relative to the scene)
// with texture coordinates from OBJ `vt` lines and from the built-in plane; a missing or broken
// image is refused at the key.

#include <covariant/scenes/obj_reader.h>
#include <covariant/scenes/scene_loader.h>
#include <covariant/util/input_error.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scratch_folder.h"

namespace covariant {
namespace {

// A 2x1 PNG: sRGB white, black (wider: the rest black).
void writePng(const std::filesystem::path& path, int width = 2) {
  std::vector<std::uint8_t> pixels = {255, 255, 255, 0, 0, 0};
  pixels.resize(std::size_t(width) * 3, 0);
  std::filesystem::create_directories(path.parent_path());
  auto png = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(png->open(path.string(), OIIO::ImageSpec(width, 1, 3, OIIO::TypeDesc::UINT8)));
  ASSERT_TRUE(png->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
  png->close();
}

std::string planeScene(const std::string& texture) {
  return R"({"camera": {"eye": [0, 2, -3], "look_at": [0, 0, 0]},
            "materials": {"checker": {"albedo": [1, 0.5, 1], "albedo_texture": ")" +
         texture +
         R"("}}, "meshes": {"floor": {"shape": "plane"}},
            "instances": [{"mesh": "floor", "material": "checker"}]})";
}

TEST(SceneTextures, AlbedoTextureOnAMaterialWithThePlanesTexcoords) {
  test::ScratchFolder dir("scene_texture");
  writePng(dir.path / "images" / "two.png");
  const Scene scene = loadScene(dir.write("scene.json", planeScene("images/two.png")).string());
  const Material& material = scene.materials.at(scene.instances.at(0).material);
  EXPECT_EQ(material.albedo, glm::dvec3(1.0, 0.5, 1.0));
  ASSERT_TRUE(material.albedoTexture.texture);
  EXPECT_EQ(material.albedoTexture.texture->width, 2);
  EXPECT_EQ(material.albedoTexture.texture->at(0, 0), glm::vec3(1.f));
  EXPECT_EQ(material.albedoTexture.texture->at(1, 0), glm::vec3(0.f));
  const TriangleMesh& plane = scene.prototypes.at(0).mesh;
  ASSERT_TRUE(plane.hasTexcoords(0));
  for (std::size_t v = 0; v < plane.positions.size(); ++v) {
    EXPECT_EQ(plane.texcoords[0][v].x, (plane.positions[v].x + 1.f) / 2.f);
    EXPECT_EQ(plane.texcoords[0][v].y, (plane.positions[v].z + 1.f) / 2.f);
  }
}

// Two materials name one file, spelled two ways; a third names another copy of it.
std::string sharedTextureScene() {
  return R"({"camera": {"eye": [0, 2, -3], "look_at": [0, 0, 0]},
            "materials": {"a": {"albedo_texture": "images/two.png"},
                          "b": {"albedo_texture": "./images/../images/two.png"},
                          "c": {"albedo_texture": "copy.png"}},
            "meshes": {"floor": {"shape": "plane"}},
            "instances": [{"mesh": "floor", "material": "a"}]})";
}

TEST(SceneTextures, ATextureUsedByManyMaterialsIsDecodedOnceAndCounted) {
  test::ScratchFolder dir("scene_texture_shared");
  constexpr int kWidth = 100'000;  // 1.2 MB of texels, 2.8 MB with the cache's copy
  writePng(dir.path / "images" / "two.png", kWidth);
  writePng(dir.path / "copy.png", kWidth);
  const std::string path = dir.write("scene.json", sharedTextureScene()).string();
  const Scene scene = loadScene(path);
  ASSERT_EQ(scene.materials.size(), 3u);
  EXPECT_EQ(scene.materials[0].albedoTexture.texture, scene.materials[1].albedoTexture.texture);
  EXPECT_NE(scene.materials[0].albedoTexture.texture, scene.materials[2].albedoTexture.texture);
  // A texture costs its texels (12 bytes each) and the image cache's copy with MIP levels.
  const std::uint64_t texture = scene.materials[0].albedoTexture.texture->memoryBytes();
  EXPECT_EQ(texture, std::uint64_t{kWidth} * 12 * 7 / 3);
  // Room for one decoded texture and the rest of the scene, not for two: "b" shares "a"'s.
  LoadLimits limits;
  limits.maxBytes = texture + texture / 2;
  try {
    loadScene(path, limits);
    ADD_FAILURE() << "loaded without room for the second texture";
  } catch (const ResourceError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path +
                                              ": /materials/c/albedo_texture: decoding "
                                              "the texture " +
                                              (dir.path / "copy.png").string() + " needs about ",
                                          0),
              0u)
        << e.what();
  }
  dir.write("scene.json", sharedTextureScene().replace(sharedTextureScene().find("copy.png"), 8,
                                                       "images/two.png"));
  EXPECT_NO_THROW(loadScene(path, limits));
}

TEST(SceneTextures, MissingOrBrokenTextureIsRefusedAtTheKey) {
  test::ScratchFolder dir("scene_texture_bad");
  dir.write("not.png", "plain text");
  for (const char* texture : {"missing.png", "not.png"}) {
    SCOPED_TRACE(texture);
    const std::string path = dir.write("scene.json", planeScene(texture)).string();
    try {
      loadScene(path);
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.location(), path + ":2:62: /materials/checker/albedo_texture");  // the key
    }
  }
}

TEST(SceneTextures, ObjTexcoordsSplitVerticesAndFlipV) {
  // Two triangles share corner positions 1 and 3 but not their texture coordinates at 3.
  const ObjReadResult obj = readObjFromString(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.25\n"
      "f 1/1 2/2 3/3\nf 1/1 3/5 4/4\n",
      "mem.obj");
  const TriangleMesh& mesh = obj.mesh;
  ASSERT_EQ(mesh.positions.size(), 5u);  // position 3 twice, with vt 3 and vt 5
  ASSERT_EQ(mesh.texcoords[0].size(), 5u);
  EXPECT_EQ(mesh.texcoords[0][mesh.triangles[0].z], glm::vec2(1.f, 0.f));  // vt 1 1, v flipped
  EXPECT_EQ(mesh.texcoords[0][mesh.triangles[1].y], glm::vec2(0.5f, 0.75f));
  EXPECT_EQ(mesh.positions[mesh.triangles[1].y], glm::vec3(1, 1, 0));
  // Without vt on every corner there are none.
  EXPECT_FALSE(readObjFromString("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3\n", "mem.obj")
                   .mesh.hasTexcoords(0));
}

}  // namespace
}  // namespace covariant
