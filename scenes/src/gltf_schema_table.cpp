// The glTF 2.0 JSON schema (github.com/KhronosGroup/glTF, specification/2.0/schema) and the
// schemas of KHR_lights_punctual, KHR_texture_transform, KHR_materials_emissive_strength,
// KHR_materials_unlit and
// EXT_mesh_gpu_instancing, as one table. Only the constraints of the schema files are here;
// what the specification says in prose (buffer view bounds, accessor sizes) is checked by
// gltf_document_check.cpp.

#include "gltf_schema.h"

namespace covariant {

namespace {

using Json = nlohmann::json;
using T = GltfType;

GltfProperty property(const char* name, GltfType type) {
  GltfProperty p;
  p.name = name;
  p.type = type;
  return p;
}

GltfProperty string(const char* name) {
  return property(name, T::kString);
}
GltfProperty number(const char* name) {
  return property(name, T::kNumber);
}
GltfProperty integer(const char* name) {
  return property(name, T::kInteger);
}
GltfProperty boolean(const char* name) {
  return property(name, T::kBoolean);
}

GltfProperty object(const char* name, const char* type) {
  GltfProperty p = property(name, T::kObject);
  p.objectType = type;
  return p;
}

GltfProperty index(const char* name, const char* reference, const char* noun) {
  GltfProperty p = property(name, T::kInteger);
  p.reference = reference;
  p.noun = noun;
  return p;
}

GltfProperty arrayOf(const char* name, GltfType items) {
  GltfProperty p = property(name, T::kArray);
  p.items = items;
  p.minItems = 1;  // every array in the glTF schema has minItems 1
  return p;
}

GltfProperty numbers(const char* name) {
  return arrayOf(name, T::kNumber);
}
GltfProperty strings(const char* name) {
  return arrayOf(name, T::kString).unique();
}

GltfProperty objects(const char* name, const char* type) {
  GltfProperty p = arrayOf(name, T::kObject);
  p.objectType = type;
  return p;
}

GltfProperty indices(const char* name, const char* reference, const char* noun) {
  GltfProperty p = arrayOf(name, T::kInteger).unique();
  p.reference = reference;
  p.noun = noun;
  p.minimum = 0;
  return p;
}

// An object of named indices (a primitive's attributes).
GltfProperty indexMap(const char* name, const char* reference, const char* noun) {
  GltfProperty p = property(name, T::kMap);
  p.items = T::kInteger;
  p.reference = reference;
  p.noun = noun;
  p.minItems = 1;
  return p;
}

// Every glTF object may have a name (most), extensions and extras.
std::vector<GltfProperty> common(std::vector<GltfProperty> properties, bool named = true) {
  if (named) properties.push_back(string("name"));
  properties.push_back(property("extensions", T::kObject));
  properties.push_back(property("extras", T::kAny));
  return properties;
}

std::vector<GltfProperty> root() {
  return common(
      {strings("extensionsUsed"), strings("extensionsRequired"), objects("accessors", "accessor"),
       objects("animations", "animation"), object("asset", "asset").require(),
       objects("buffers", "buffer"), objects("bufferViews", "bufferView"),
       objects("cameras", "camera"), objects("images", "image"), objects("materials", "material"),
       objects("meshes", "mesh"), objects("nodes", "node"), objects("samplers", "sampler"),
       index("scene", "/scenes", "scene"), objects("scenes", "scene"), objects("skins", "skin"),
       objects("textures", "texture")},
      false);
}

std::vector<GltfObjectType> coreTypes() {
  const std::vector<Json> componentTypes{5120, 5121, 5122, 5123, 5125, 5126};
  const std::vector<Json> wrapModes{33071, 33648, 10497};
  return {
      {"glTF", root()},
      {"asset", common({string("copyright"), string("generator"), string("version").require(),
                        string("minVersion")},
                       false)},
      {"accessor",
       common({index("bufferView", "/bufferViews", "buffer view"), integer("byteOffset").atLeast(0),
               integer("componentType").require().among(componentTypes), boolean("normalized"),
               integer("count").require().atLeast(1),
               string("type").require().among(
                   {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"}),
               numbers("max").count(1, 16), numbers("min").count(1, 16),
               object("sparse", "accessor.sparse")})},
      {"accessor.sparse", common({integer("count").require().atLeast(1),
                                  object("indices", "accessor.sparse.indices").require(),
                                  object("values", "accessor.sparse.values").require()},
                                 false)},
      {"accessor.sparse.indices",
       common({index("bufferView", "/bufferViews", "buffer view").require(),
               integer("byteOffset").atLeast(0),
               integer("componentType").require().among({5121, 5123, 5125})},
              false)},
      {"accessor.sparse.values",
       common({index("bufferView", "/bufferViews", "buffer view").require(),
               integer("byteOffset").atLeast(0)},
              false)},
      {"animation", common({objects("channels", "animation.channel").require(),
                            objects("samplers", "animation.sampler").require()})},
      {"animation.channel",
       common({index("sampler", "@animation/samplers", "animation sampler").require(),
               object("target", "animation.channel.target").require()},
              false)},
      {"animation.channel.target",
       common({index("node", "/nodes", "node"),
               string("path").require().among({"translation", "rotation", "scale", "weights"})},
              false)},
      {"animation.sampler",
       common({index("input", "/accessors", "accessor").require(),
               string("interpolation").among({"LINEAR", "STEP", "CUBICSPLINE"}),
               index("output", "/accessors", "accessor").require()},
              false)},
      {"buffer", common({string("uri"), integer("byteLength").require().atLeast(1)})},
      {"bufferView",
       common({index("buffer", "/buffers", "buffer").require(), integer("byteOffset").atLeast(0),
               integer("byteLength").require().atLeast(1),
               integer("byteStride").range(4, 252).multiple(4),
               integer("target").among({34962, 34963})})},
      {"camera", common({object("orthographic", "camera.orthographic"),
                         object("perspective", "camera.perspective"),
                         string("type").require().among({"perspective", "orthographic"})})},
      {"camera.orthographic",
       common({number("xmag").require(), number("ymag").require(),
               number("zfar").require().above(0), number("znear").require().atLeast(0)},
              false)},
      {"camera.perspective",
       common({number("aspectRatio").above(0), number("yfov").require().above(0),
               number("zfar").above(0), number("znear").require().above(0)},
              false)},
      // image/ktx2 is KHR_texture_basisu's addition (checked in gltf_document_check.cpp).
      {"image",
       common({string("uri"), string("mimeType").among({"image/jpeg", "image/png", "image/ktx2"}),
               index("bufferView", "/bufferViews", "buffer view")})},
      {"material", common({object("pbrMetallicRoughness", "material.pbrMetallicRoughness"),
                           object("normalTexture", "material.normalTextureInfo"),
                           object("occlusionTexture", "material.occlusionTextureInfo"),
                           object("emissiveTexture", "textureInfo"),
                           numbers("emissiveFactor").sized({3}).range(0, 1),
                           string("alphaMode").among({"OPAQUE", "MASK", "BLEND"}),
                           number("alphaCutoff").atLeast(0), boolean("doubleSided")})},
      {"material.pbrMetallicRoughness",
       common({numbers("baseColorFactor").sized({4}).range(0, 1),
               object("baseColorTexture", "textureInfo"), number("metallicFactor").range(0, 1),
               number("roughnessFactor").range(0, 1),
               object("metallicRoughnessTexture", "textureInfo")},
              false)},
      {"textureInfo",
       common({index("index", "/textures", "texture").require(), integer("texCoord").atLeast(0)},
              false)},
      {"material.normalTextureInfo", common({index("index", "/textures", "texture").require(),
                                             integer("texCoord").atLeast(0), number("scale")},
                                            false)},
      {"material.occlusionTextureInfo",
       common({index("index", "/textures", "texture").require(), integer("texCoord").atLeast(0),
               number("strength").range(0, 1)},
              false)},
      {"mesh", common({objects("primitives", "mesh.primitive").require(), numbers("weights")})},
      {"mesh.primitive",
       common(
           {indexMap("attributes", "/accessors", "accessor").require(),
            index("indices", "/accessors", "accessor"), index("material", "/materials", "material"),
            integer("mode").range(0, 6), objects("targets", "mesh.primitive.target")},
           false)},
      {"node", common({index("camera", "/cameras", "camera"), indices("children", "/nodes", "node"),
                       index("skin", "/skins", "skin"), numbers("matrix").sized({16}),
                       index("mesh", "/meshes", "mesh"),
                       numbers("rotation").sized({4}).range(-1, 1), numbers("scale").sized({3}),
                       numbers("translation").sized({3}), numbers("weights")})},
      {"sampler", common({integer("magFilter").among({9728, 9729}),
                          integer("minFilter").among({9728, 9729, 9984, 9985, 9986, 9987}),
                          integer("wrapS").among(wrapModes), integer("wrapT").among(wrapModes)})},
      {"scene", common({indices("nodes", "/nodes", "node")})},
      {"skin", common({index("inverseBindMatrices", "/accessors", "accessor"),
                       index("skeleton", "/nodes", "node"),
                       indices("joints", "/nodes", "node").require()})},
      {"texture",
       common({index("sampler", "/samplers", "sampler"), index("source", "/images", "image")})},
  };
}

// A morph target: any attribute names, each an accessor.
GltfObjectType morphTarget() {
  GltfProperty values = indexMap("*", "/accessors", "accessor");
  values.type = T::kInteger;
  return {"mesh.primitive.target", {values}};
}

std::vector<GltfObjectType> extensionTypes() {
  return {
      {"KHR_lights_punctual.root",
       common({objects("lights", "KHR_lights_punctual.light").require()}, false)},
      {"KHR_lights_punctual.light",
       common({numbers("color").sized({3}).range(0, 1), number("intensity").atLeast(0),
               object("spot", "KHR_lights_punctual.spot"),
               string("type").require().among({"directional", "point", "spot"}),
               number("range").above(0)})},
      {"KHR_lights_punctual.spot",
       common({number("innerConeAngle").range(0, 1.5707963267948966),
               number("outerConeAngle").above(0).range(0, 1.5707963267948966)},
              false)},
      {"KHR_lights_punctual.node",
       common({index("light", "/extensions/KHR_lights_punctual/lights", "light").require()},
              false)},
      {"KHR_texture_transform",
       common({numbers("offset").sized({2}), number("rotation"), numbers("scale").sized({2}),
               integer("texCoord").atLeast(0)},
              false)},
      {"KHR_materials_emissive_strength", common({number("emissiveStrength").atLeast(0)}, false)},
      {"KHR_materials_unlit", common({}, false)},
      {"EXT_mesh_gpu_instancing",
       common({indexMap("attributes", "/accessors", "accessor").require()}, false)},
  };
}

GltfSchema buildSchema() {
  GltfSchema schema;
  schema.types = coreTypes();
  schema.types.push_back(morphTarget());
  for (GltfObjectType& type : extensionTypes()) schema.types.push_back(std::move(type));
  for (const char* host :
       {"textureInfo", "material.normalTextureInfo", "material.occlusionTextureInfo"})
    schema.extensions.push_back({host, "KHR_texture_transform", "KHR_texture_transform"});
  schema.extensions.push_back({"glTF", "KHR_lights_punctual", "KHR_lights_punctual.root"});
  schema.extensions.push_back({"node", "KHR_lights_punctual", "KHR_lights_punctual.node"});
  schema.extensions.push_back({"node", "EXT_mesh_gpu_instancing", "EXT_mesh_gpu_instancing"});
  schema.extensions.push_back(
      {"material", "KHR_materials_emissive_strength", "KHR_materials_emissive_strength"});
  schema.extensions.push_back({"material", "KHR_materials_unlit", "KHR_materials_unlit"});
  return schema;
}

}  // namespace

const GltfSchema& gltfSchema() {
  static const GltfSchema schema = buildSchema();
  return schema;
}

}  // namespace covariant
