// The scene file format v1: camera, lights, materials, meshes and the instance tree. The parts
// it stands on have their own files: json_document (syntax), json_node (typed values and where
// they are), transform_grammar, mesh_spec, group_walker and load_estimates.

#include <covariant/scenes/scene_loader.h>
#include <covariant/util/format_bytes.h>

#include <covariant/scenes/default_lighting.h>
#include <covariant/scenes/gltf_loader.h>
#include <covariant/scenes/image_size.h>
#include <covariant/scenes/scene_entries.h>
#include <covariant/util/file_source.h>
#include <covariant/util/input_error.h>
#include <covariant/util/input_file.h>
#include <covariant/util/nearest_name.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "default_material.h"
#include "environment_image.h"
#include "group_walker.h"
#include "json_document.h"
#include "json_node.h"
#include "json_pointer_offset.h"
#include "load_estimates.h"
#include "mesh_spec.h"
#include "pointer_error.h"
#include "scene_textures.h"
#include "transform_check.h"
#include "transform_grammar.h"

namespace covariant {

namespace {

// Leaf pointers of pathologically deep trees could need depth x leaves bytes.
constexpr std::size_t kMaxPointerBytes = std::size_t{1} << 30;
constexpr double kMaxIntensity = 1e12;
constexpr double kMaxShininess = 1e6;
constexpr double kMaxNormalScale = 1e6;

void parseCameraLens(Camera& camera, const JsonNode& node) {
  if (auto fov = node.find("fov_y_deg")) {
    camera.fovYDeg = fov->number();
    if (!(camera.fovYDeg > 0.0 && camera.fovYDeg < 180.0))
      fov->fail("fov_y_deg must be between 0 and 180 (exclusive), got " +
                formatNumber(camera.fovYDeg));
  }
  if (auto resolution = node.find("resolution")) {
    resolution->arraySize(2);
    camera.width = resolution->at(0).integer(1, kMaxImageSide);
    camera.height = resolution->at(1).integer(1, kMaxImageSide);
    const std::string problem = imageSizeProblem(camera.width, camera.height);
    if (!problem.empty()) resolution->fail("resolution " + problem);
  }
}

Camera parseCamera(const JsonNode& node) {
  node.expectObject({"eye", "look_at", "up", "fov_y_deg", "resolution"});
  Camera camera;
  camera.eye = node.at("eye").point();
  const JsonNode lookAt = node.at("look_at");
  camera.lookAt = lookAt.point();
  const double distance = glm::length(camera.lookAt - camera.eye);
  if (!(distance > 0.0)) lookAt.fail("look_at must differ from eye");
  if (!std::isfinite(distance)) lookAt.fail("eye and look_at are too far apart");
  std::optional<JsonNode> up = node.find("up");
  if (up) camera.up = up->nonZeroVec3();
  const glm::dvec3 f = (camera.lookAt - camera.eye) / distance;
  if (glm::length(glm::cross(f, glm::normalize(camera.up))) < 1e-9) {
    if (up) up->fail("up is parallel to the view direction");
    node.fail("the view direction is vertical, parallel to the default up [0, 1, 0]; give \"up\"");
  }
  parseCameraLens(camera, node);
  return camera;
}

// A spot light's cone: half-angles in degrees, 0 <= inner < outer <= 90 (glTF's rule).
void parseSpotCone(const JsonNode& node, Light& light) {
  double inner = 0.0, outer = glm::degrees(light.outerCone);
  std::optional<JsonNode> outerNode = node.find("outer_cone_deg");
  if (auto n = node.find("inner_cone_deg")) inner = n->number(0.0, 90.0, "in [0, 90)");
  if (outerNode) outer = outerNode->number(0.0, 90.0, "in (0, 90]");
  if (!(outer > inner)) {
    const std::string why = "outer_cone_deg must be larger than inner_cone_deg";
    if (outerNode) outerNode->fail(why);
    node.fail(why);
  }
  light.innerCone = glm::radians(inner);
  light.outerCone = glm::radians(outer);
}

// What an environment light's "file" needs: where relative paths start, the load's memory budget
// and cap on one file, and where a warning about the image goes.
struct LightFiles {
  std::filesystem::path folder;
  LoadBudget& budget;
  std::uint64_t maxFileBytes;
  std::vector<std::string>& warnings;
};

// "environment": an equirectangular image (or none: uniform), turned about +y by rotate_deg.
void parseEnvironment(const JsonNode& node, Light& light, LightFiles& files) {
  node.expectObject({"type", "file", "color", "intensity", "rotate_deg", "shadows"});
  light.type = LightType::kEnvironment;
  if (auto file = node.find("file"))
    light.image =
        readEnvironmentImage(*file, files.folder, files.budget, files.maxFileBytes, files.warnings);
  if (auto rotate = node.find("rotate_deg")) light.rotation = glm::radians(rotate->number());
}

Light parseLight(const JsonNode& node, LightFiles& files) {
  node.requireTypeObject();
  Light light;
  const JsonNode type = node.at("type");
  const std::string& name = type.string();
  if (name == "directional") {
    node.expectObject({"type", "direction", "color", "intensity", "shadows"});
    light.type = LightType::kDirectional;
    light.direction = glm::normalize(node.at("direction").nonZeroVec3());
  } else if (name == "point") {
    node.expectObject({"type", "position", "color", "intensity", "shadows"});
    light.type = LightType::kPoint;
    light.position = node.at("position").point();
  } else if (name == "spot") {
    node.expectObject({"type", "position", "direction", "inner_cone_deg", "outer_cone_deg", "color",
                       "intensity", "shadows"});
    light.type = LightType::kSpot;
    light.position = node.at("position").point();
    light.direction = glm::normalize(node.at("direction").nonZeroVec3());
    parseSpotCone(node, light);
  } else if (name == "ambient") {
    node.expectObject({"type", "color", "intensity"});
    light.type = LightType::kAmbient;
  } else if (name == "environment") {
    parseEnvironment(node, light, files);
  } else {
    type.fail("unknown light type " + inQuotes(name) +
              " (expected directional, point, spot, ambient or environment)");
  }
  if (auto color = node.find("color")) light.color = color->colour();
  if (auto intensity = node.find("intensity"))
    light.intensity = intensity->number(0.0, kMaxIntensity, "in 0..1e12");
  if (auto shadows = node.find("shadows")) light.shadows = shadows->boolean();
  return light;
}

// The keys of normal maps, alpha and sidedness, the same for every material type: "normal_texture"
// (a linear PNG or JPEG) with "normal_scale", "alpha" (times the albedo texture's alpha channel),
// "alpha_mode" (opaque, mask, blend), "alpha_cutoff", "double_sided".
void parseSurface(const JsonNode& node, Material& material, SceneTextures& textures) {
  if (auto texture = node.find("normal_texture"))
    material.normalTexture.texture = textures.image(*texture, TexelEncoding::kLinear).color;
  if (auto scale = node.find("normal_scale"))
    material.normalScale = scale->number(-kMaxNormalScale, kMaxNormalScale, "in -1e6..1e6");
  if (auto alpha = node.find("alpha")) material.alpha = alpha->number(0.0, 1.0, "in 0..1");
  if (auto mode = node.find("alpha_mode")) {
    const std::string& name = mode->string();
    if (name == "opaque")
      material.alphaMode = AlphaMode::kOpaque;
    else if (name == "mask")
      material.alphaMode = AlphaMode::kMask;
    else if (name == "blend")
      material.alphaMode = AlphaMode::kBlend;
    else
      mode->fail("unknown alpha mode " + inQuotes(name) + " (expected opaque, mask or blend)");
  }
  if (auto cutoff = node.find("alpha_cutoff"))
    material.alphaCutoff = cutoff->number(0.0, 1.0, "in 0..1");
  if (auto sided = node.find("double_sided")) material.doubleSided = sided->boolean();
}

// "type": "pbr", glTF's metallic-roughness: base colour, metallic, roughness, emission and
// their textures. Defaults differ from glTF's (metallic 1, roughness 1) where a scene author
// would be surprised: an unspecified pbr material is a rough-ish dielectric.
void parsePbrMaterial(const JsonNode& node, SceneTextures& textures, Material& material) {
  node.expectObject({"type", "base_color", "metallic", "roughness", "emissive", "emissive_strength",
                     "base_color_texture", "metallic_roughness_texture", "occlusion_texture",
                     "occlusion_strength", "emissive_texture", "unlit", "alpha", "normal_texture",
                     "normal_scale", "alpha_mode", "alpha_cutoff", "double_sided"});
  material.type = MaterialType::kPbr;
  material.metallic = 0.0;
  material.roughness = 0.5;
  if (auto n = node.find("base_color")) material.albedo = n->colour();
  if (auto n = node.find("metallic")) material.metallic = n->number(0.0, 1.0, "in [0, 1]");
  if (auto n = node.find("roughness")) material.roughness = n->number(0.0, 1.0, "in [0, 1]");
  if (auto n = node.find("emissive")) material.emission = n->colour();
  if (auto n = node.find("emissive_strength"))
    material.emission *= n->number(0.0, kMaxIntensity, "in 0..1e12");
  if (auto n = node.find("occlusion_strength"))
    material.occlusionStrength = n->number(0.0, 1.0, "in [0, 1]");
  if (auto n = node.find("unlit")) material.unlit = n->boolean();
  if (auto n = node.find("base_color_texture")) {
    const DecodedImage image = textures.image(*n, TexelEncoding::kSrgb);
    material.albedoTexture.texture = image.color;
    material.alphaTexture.texture = image.alpha;
  }
  if (auto n = node.find("emissive_texture"))
    material.emissionTexture.texture = textures.image(*n, TexelEncoding::kSrgb).color;
  if (auto n = node.find("metallic_roughness_texture"))
    material.metallicRoughnessTexture.texture = textures.image(*n, TexelEncoding::kLinear).color;
  if (auto n = node.find("occlusion_texture"))
    material.occlusionTexture.texture = textures.image(*n, TexelEncoding::kLinear).color;
  parseSurface(node, material, textures);
}

// "albedo_texture": an image file (PNG or JPEG, sRGB) relative to the scene's folder, sampled
// with texture coordinate set 0, repeating, bilinear, MIP levels blended.
Material parseMaterial(const std::string& name, const JsonNode& node, SceneTextures& textures) {
  Material material;
  material.name = name;
  node.requireTypeObject();
  std::string type = "diffuse";
  if (auto t = node.find("type")) {
    type = t->string();
    if (type != "diffuse" && type != "phong" && type != "pbr")
      t->fail("unknown material type " + inQuotes(type) + " (expected diffuse, phong or pbr)");
  }
  if (type == "pbr") {
    parsePbrMaterial(node, textures, material);
    return material;
  }
  if (type == "diffuse") {
    node.expectObject({"type", "albedo", "albedo_texture", "alpha", "normal_texture",
                       "normal_scale", "alpha_mode", "alpha_cutoff", "double_sided"});
  } else {
    node.expectObject({"type", "albedo", "albedo_texture", "specular", "shininess", "alpha",
                       "normal_texture", "normal_scale", "alpha_mode", "alpha_cutoff",
                       "double_sided"});
    material.type = MaterialType::kPhong;
    if (auto s = node.find("specular")) material.specular = s->colour();
    if (auto s = node.find("shininess")) {
      material.shininess = s->number(0.0, kMaxShininess, "in (0, 1e6]");
      // An exponent of 0 is no highlight but a step: specular wherever n.h > 0.
      if (material.shininess == 0.0) s->fail("expected a number in (0, 1e6], got 0");
    }
  }
  if (auto albedo = node.find("albedo")) material.albedo = albedo->colour();
  if (auto texture = node.find("albedo_texture")) {
    const DecodedImage image = textures.image(*texture, TexelEncoding::kSrgb);
    material.albedoTexture.texture = image.color;
    material.alphaTexture.texture = image.alpha;
  }
  parseSurface(node, material, textures);
  return material;
}

// "unknown mesh \"bx\" (did you mean \"box\"? known: box, sphere)"
std::string unknownName(const char* what, const std::string& typed,
                        const std::vector<std::string>& known) {
  std::string hint = known.empty() ? std::string("none is defined") : "known: " + listNames(known);
  if (const auto nearest = nearestName(typed, known))
    hint = "did you mean " + inQuotes(*nearest) + "? " + hint;
  return std::string("unknown ") + what + " " + inQuotes(typed) + " (" + hint + ")";
}

// Adds the name of `at` to `names` if it is an instance entry with a string "name".
void appendEntryName(const Json& at, std::string& names) {
  const bool entry = at.is_object() && (at.contains("mesh") || at.contains("group"));
  const auto name = entry ? at.find("name") : at.end();
  if (entry && name != at.end() && name->is_string())
    names += (names.empty() ? "" : " > ") + name->get<std::string>();
}

// The names of the instance entries on the way down `tokens` from `at`, starting with token
// `from`, after `names` (those above `at`): "car > wheel", for messages.
std::string namesAlong(const Json* at, const std::vector<std::string>& tokens, std::size_t from,
                       std::string names) {
  for (std::size_t t = from; t < tokens.size(); ++t) {
    const std::string& token = tokens[t];
    if (at->is_object()) {
      const auto it = at->find(token);
      if (it == at->end()) break;
      at = &*it;
      continue;
    }
    char* end = nullptr;
    const unsigned long long index = std::strtoull(token.c_str(), &end, 10);
    if (!at->is_array() || *end != '\0' || index >= at->size()) break;
    at = &(*at)[index];
    appendEntryName(*at, names);
  }
  return names;
}

std::string namesAlong(const Json& root, const std::string& pointer) {
  return namesAlong(&root, pointerTokens(pointer), 0, "");
}

// Leaf instances and the bytes of their pointers, counted element by element of "instances"
// while the document is parsed, before anything is allocated for them.
struct LeafCount {
  std::size_t leaves = 0;
  std::size_t pointerBytes = 0;
};

// `items` holds the list's elements from `firstIndex` on.
void countLeaves(const Json& items, std::size_t firstIndex, LeafCount& count) {
  struct Empty {};
  walkGroups(
      items, Empty{},
      [&](const Json& item, const std::string& pointer, const Empty&, std::size_t,
          Empty&) -> const Json* {
        if (item.is_object()) {
          const auto group = item.find("group");
          if (group != item.end() && group->is_array()) return &*group;
        }
        ++count.leaves;
        count.pointerBytes += pointer.size();
        return nullptr;
      },
      firstIndex);
}

// One streamed element as a list of one, moved, not copied.
Json listOf(Json& element) {
  Json list = Json::array();
  list.push_back(std::move(element));
  return list;
}

// Calls add(key, node) for each member of the object `node`, in file order.
template <class Add>
void forEachMember(const JsonNode& node, Add&& add) {
  node.requireTypeObject();
  for (const auto& item : node.json().items())
    add(item.key(), node.child(item.key(), item.value()));
}

class Loader {
 public:
  // `text` is parsed a second time for the instances, one element of the list at a time.
  Loader(const std::string& file, const std::string& text, const LoadLimits& limits,
         std::uint64_t documentBytes, const LeafCount& leaves)
      : file_(file),
        text_(text),
        limits_(limits),
        leafCount_(leaves),
        budget_(file, limits.maxBytes, documentBytes) {
    folder_ = std::filesystem::path(file).parent_path();
    if (folder_.empty()) folder_ = ".";
  }

  Scene load(const Json& json) {
    const std::string empty;
    const JsonNode root(json, file_, &empty, "");
    root.expectObject({"camera", "background", "lights", "materials", "meshes", "instances"});
    scene_.path = file_;
    scene_.camera = parseCamera(root.at("camera"));
    if (auto background = root.find("background")) scene_.background = background->colour();
    if (auto lights = root.find("lights")) parseLights(*lights);
    if (auto materials = root.find("materials")) {
      SceneTextures textures(folder_, limits_.maxBytes / 10, budget_);
      forEachMember(*materials, [&](const std::string& name, const JsonNode& node) {
        materialIndex_.emplace(name, static_cast<std::uint32_t>(scene_.materials.size()));
        scene_.materials.push_back(parseMaterial(name, node, textures));
      });
    }
    if (auto meshes = root.find("meshes"))
      forEachMember(*meshes, [this](const std::string& name, const JsonNode& node) {
        meshIndex_.emplace(name, static_cast<std::uint32_t>(meshes_.size()));
        meshes_.push_back(parseMesh(name, node, folder_));
      });
    if (auto instances = root.find("instances")) {
      instances->arraySize();
      scene_.instances.reserve(checkLeafCount());
      flattenInstances();
    }
    buildPrototypes();
    lightIfUnlit(root);
    generateMissingTangents(scene_);
    return std::move(scene_);
  }

  // At most one environment: it is what every ray that leaves the scene sees.
  void parseLights(const JsonNode& lights) {
    const std::size_t n = lights.arraySize();
    LightFiles files{folder_, budget_, limits_.maxBytes / 4, scene_.warnings};
    std::optional<std::size_t> environment;
    for (std::size_t i = 0; i < n; ++i) {
      scene_.lights.push_back(parseLight(lights.at(i), files));
      if (scene_.lights.back().type != LightType::kEnvironment) continue;
      if (environment)
        lights.at(i).fail("a scene has one environment light at most, and /lights/" +
                          std::to_string(*environment) + " is one");
      environment = i;
    }
  }

  // Without lights and emissive materials the image would be black (default_lighting.h).
  void lightIfUnlit(const JsonNode& root) {
    covariant::lightIfUnlit(scene_,
                            root.find("lights") ? pointerLocation(file_, text_, "/lights") : file_);
  }

  // For an error inside an instance entry: the names of the entries on the way to it, which the
  // document (without its instances) no longer has.
  const std::optional<std::string>& streamedNames() const { return streamedNames_; }

 private:
  // Stands for "the glTF file's own materials" until addGltfInstances resolves it.
  static constexpr std::uint32_t kFileMaterials = std::numeric_limits<std::uint32_t>::max();

  // The leaves were counted while parsing, so that a huge scene fails before using memory.
  std::size_t checkLeafCount() {
    const std::size_t leaves = leafCount_.leaves, pointerBytes = leafCount_.pointerBytes;
    if (leaves > limits_.maxInstances)
      throw ResourceError(locationOf(file_, "/instances") + ": the scene has " +
                          std::to_string(leaves) + " leaf instances, more than the limit of " +
                          std::to_string(limits_.maxInstances));
    if (pointerBytes > kMaxPointerBytes)
      throw ResourceError(locationOf(file_, "/instances") +
                          ": groups are nested too deeply for this many instances");
    // Pointers are not stored per leaf: one source per list, bounded by the leaves' share here.
    budget_.commit(std::uint64_t{leaves} * (sizeof(Instance) + 16), "/instances",
                   "the " + std::to_string(leaves) + " leaf instances");
    return leaves;
  }

  // The second parse of the text: each element of "instances" is flattened as soon as it is
  // read and then dropped, so that the list is never held whole.
  void flattenInstances() {
    parseJsonDocument<Json>(
        text_, file_, StreamedArray<Json>{"instances", [this](Json& element, std::size_t index) {
                                            flattenElement(listOf(element), index);
                                          }});
    closeNamedGroups(0);
  }

  void flattenElement(const Json& list, std::size_t index) {
    auto visit = [this](const Json& item, const std::string& pointer, const Affine& worldFromGroup,
                        std::size_t depth, Affine& inner) -> const Json* {
      return visitEntry(item, pointer, worldFromGroup, depth, inner);
    };
    try {
      walkGroups(list, Affine{}, visit, index);
    } catch (const PointerError& e) {
      std::string names;
      appendEntryName(list[0], names);
      streamedNames_ = namesAlong(&list[0], pointerTokens(e.pointer()), 2, names);
      throw;
    }
  }

  // The enclosing groups' transforms compose as worldFromGroup.
  const Json* visitEntry(const Json& item, const std::string& pointer, const Affine& worldFromGroup,
                         std::size_t depth, Affine& inner) {
    const JsonNode node(item, file_, &pointer, "");
    node.requireTypeObject();
    closeNamedGroups(depth);
    if (node.json().contains("group")) {
      if (node.json().contains("mesh"))
        node.fail("an instance has either \"mesh\" or \"group\", not both");
      return enterGroup(node, worldFromGroup, depth, inner);
    }
    const auto first = static_cast<std::uint32_t>(scene_.instances.size());
    std::optional<std::string> name = entryName(node);
    if (name) {  // open while a glTF mesh's named nodes are added inside it
      addName(first, std::move(*name));
      openNames_.emplace_back(depth, static_cast<std::uint32_t>(scene_.instanceNames.size() - 1));
    }
    addLeaf(node, worldFromGroup, depth > 0);
    if (name) closeNamedGroups(depth);
    return nullptr;
  }

  // The entry's "name", a non-empty string, if it has one.
  static std::optional<std::string> entryName(const JsonNode& node) {
    const std::optional<JsonNode> name = node.find("name");
    if (!name) return std::nullopt;
    if (name->string().empty()) name->fail("a name must not be empty");
    return name->string();
  }

  // Names the instances from `first` to those added so far (a group's grow as it is read).
  void addName(std::uint32_t first, std::string name) {
    const std::uint32_t parent =
        openNames_.empty() ? InstanceName::kNoParent : openNames_.back().second;
    const auto end = static_cast<std::uint32_t>(scene_.instances.size());
    scene_.instanceNames.push_back({first, end, parent, std::move(name)});
  }

  // Named groups at `depth` or deeper are complete once an entry at `depth` is reached.
  void closeNamedGroups(std::size_t depth) {
    while (!openNames_.empty() && openNames_.back().first >= depth) {
      scene_.instanceNames[openNames_.back().second].end =
          static_cast<std::uint32_t>(scene_.instances.size());
      openNames_.pop_back();
    }
  }

  const Json* enterGroup(const JsonNode& node, const Affine& worldFromGroup, std::size_t depth,
                         Affine& inner) {
    node.expectObject({"group", "transform", "name"});
    if (auto name = entryName(node)) {
      addName(static_cast<std::uint32_t>(scene_.instances.size()), std::move(*name));
      openNames_.emplace_back(depth, static_cast<std::uint32_t>(scene_.instanceNames.size() - 1));
    }
    inner = worldFromGroup * parseOwnTransform(node, limits_);
    if (depth > 0) checkComposedTransform(inner, limits_, node);
    const JsonNode group = node.at("group");
    group.arraySize();
    return &group.json();
  }

  void addLeaf(const JsonNode& node, const Affine& worldFromGroup, bool nested) {
    node.expectObject({"mesh", "material", "transform", "name"});
    Instance instance;
    const JsonNode mesh = node.at("mesh");
    const auto meshIt = meshIndex_.find(mesh.string());
    if (meshIt == meshIndex_.end()) mesh.fail(unknownName("mesh", mesh.string(), meshNames()));
    instance.prototype = meshIt->second;  // a mesh index until buildPrototypes remaps it
    const bool gltf = meshes_[meshIt->second].source == MeshSource::kGltf;
    if (auto material = node.find("material")) {
      const auto it = materialIndex_.find(material->string());
      if (it == materialIndex_.end())
        material->fail(unknownName("material", material->string(), materialNames()));
      instance.material = it->second;
    } else {
      instance.material = gltf ? kFileMaterials : defaultMaterialIndex();
    }
    instance.worldFromObject = worldFromGroup * parseOwnTransform(node, limits_);
    if (nested) checkComposedTransform(instance.worldFromObject, limits_, node);
    const std::string pointer = node.pointer();
    if (gltf) {
      addGltfInstances(instance, pointer);
    } else {
      placeInList(instance, pointer);
      scene_.instances.push_back(std::move(instance));
      localPrototype_.push_back(0);
    }
  }

  // A leaf's pointer is its list's pointer, shared by the list's leaves, plus its index.
  void placeInList(Instance& instance, const std::string& pointer) {
    const std::size_t slash = pointer.rfind('/');
    const std::string list = pointer.substr(0, slash);
    auto [it, added] =
        listSource_.try_emplace(list, static_cast<std::uint32_t>(scene_.instanceSources.size()));
    if (added) scene_.instanceSources.push_back({list, "/", ""});
    instance.source = it->second;
    instance.element = static_cast<std::uint32_t>(std::stoul(pointer.substr(slash + 1)));
  }

  // A glTF mesh entry: the file's nodes become leaf instances composed under the referencing
  // instance's transform, with the file's materials unless the instance names one. The file's
  // cameras and lights are ignored.
  void addGltfInstances(const Instance& reference, const std::string& pointer) {
    const std::uint32_t mesh = reference.prototype;
    const GltfImport& imported = gltfImport(mesh);
    if (imported.instances.size() >
        limits_.maxInstances - std::min(limits_.maxInstances, scene_.instances.size()))
      throw ResourceError(locationOf(file_, pointer) + ": the scene expands to more than " +
                          std::to_string(limits_.maxInstances) + " leaf instances");
    const bool fileMaterials = reference.material == kFileMaterials;
    const std::uint32_t materialBase = fileMaterials ? gltfMaterials(mesh) : 0;
    // The file's sources, each under the referencing instance: "/instances/1 (glTF /nodes/0)".
    const auto sourceBase = static_cast<std::uint32_t>(scene_.instanceSources.size());
    for (const InstanceSource& part : imported.instanceSources)
      scene_.instanceSources.push_back(
          {pointer + " (glTF " + part.prefix, part.glue, part.suffix + ")"});
    addGltfNames(imported.instanceNames);
    for (const Instance& part : imported.instances) {
      Instance instance;
      instance.prototype = mesh;
      instance.material = fileMaterials ? materialBase + part.material : reference.material;
      instance.source = sourceBase + part.source;
      instance.element = part.element;
      instance.worldFromObject = reference.worldFromObject * part.worldFromObject;
      const std::string problem = transformProblem(
          instance.worldFromObject, limits_,
          "transform composed with glTF " + instancePointer(imported.instanceSources, part));
      if (!problem.empty()) throw PointerError(file_, pointer + "/transform", problem);
      scene_.instances.push_back(std::move(instance));
      localPrototype_.push_back(part.prototype);
    }
  }

  // The glTF file's node names, over the instances about to be added, inside the entry's names.
  void addGltfNames(const std::vector<InstanceName>& names) {
    const auto base = static_cast<std::uint32_t>(scene_.instances.size());
    const auto nameBase = static_cast<std::uint32_t>(scene_.instanceNames.size());
    const std::uint32_t outer =
        openNames_.empty() ? InstanceName::kNoParent : openNames_.back().second;
    for (const InstanceName& name : names)
      scene_.instanceNames.push_back(
          {base + name.first, base + name.end,
           name.parent == InstanceName::kNoParent ? outer : nameBase + name.parent, name.name});
  }

  const GltfImport& gltfImport(std::uint32_t mesh) {
    auto it = gltfImports_.find(mesh);
    if (it != gltfImports_.end()) return it->second;
    try {
      return gltfImports_.emplace(mesh, importGltf(meshes_[mesh].file, limits_)).first->second;
    } catch (const InputError& e) {
      throw PointerError(file_, meshes_[mesh].pointer + "/file", e.what());
    }
  }

  // The import's materials, added once per mesh entry and named "MESH/MATERIAL".
  std::uint32_t gltfMaterials(std::uint32_t mesh) {
    const auto it = gltfMaterialBase_.find(mesh);
    if (it != gltfMaterialBase_.end()) return it->second;
    const auto base = static_cast<std::uint32_t>(scene_.materials.size());
    for (Material material : gltfImports_.at(mesh).materials) {
      material.name = meshes_[mesh].name + "/" + material.name;
      scene_.materials.push_back(std::move(material));
    }
    gltfMaterialBase_.emplace(mesh, base);
    return base;
  }

  // The names an instance can give, in the order defined.
  std::vector<std::string> meshNames() const {
    std::vector<std::string> names;
    for (const MeshSpec& mesh : meshes_) names.push_back(mesh.name);
    return names;
  }
  std::vector<std::string> materialNames() const {
    std::vector<std::string> names;
    for (const Material& material : scene_.materials)
      if (materialIndex_.count(material.name)) names.push_back(material.name);
    return names;
  }

  // The default material (default_material.h), added only when an instance needs it; a
  // material the file names "default" serves instead.
  std::uint32_t defaultMaterialIndex() {
    const Material material = defaultMaterial();
    const auto it = materialIndex_.find(material.name);
    if (it != materialIndex_.end()) return it->second;
    const auto index = static_cast<std::uint32_t>(scene_.materials.size());
    scene_.materials.push_back(material);
    materialIndex_.emplace(material.name, index);
    return index;
  }

  // Only meshes that some instance uses become prototypes, in the order they are defined.
  void buildPrototypes() {
    constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> remap(meshes_.size(), kUnused);
    for (const Instance& instance : scene_.instances) remap[instance.prototype] = 0;
    for (std::size_t i = 0; i < meshes_.size(); ++i) {
      if (remap[i] != kUnused)
        budget_.commit(estimateMeshBytes(meshes_[i]), meshes_[i].pointer, "building the meshes");
    }
    for (std::size_t i = 0; i < meshes_.size(); ++i) {
      if (remap[i] == kUnused) continue;
      remap[i] = static_cast<std::uint32_t>(scene_.prototypes.size());
      addPrototypes(static_cast<std::uint32_t>(i));
    }
    for (std::size_t k = 0; k < scene_.instances.size(); ++k)
      scene_.instances[k].prototype = remap[scene_.instances[k].prototype] + localPrototype_[k];
  }

  void addPrototypes(std::uint32_t mesh) {
    const MeshSpec& spec = meshes_[mesh];
    if (spec.source != MeshSource::kGltf) {
      // estimateMeshBytes charged ten bytes of mesh per byte of an OBJ file to the budget.
      scene_.prototypes.push_back(buildPrototype(spec, file_, limits_.maxBytes / 10));
      return;
    }
    for (Prototype& prototype : gltfImports_.at(mesh).prototypes) {
      prototype.name = spec.name + "/" + prototype.name;
      scene_.prototypes.push_back(std::move(prototype));
    }
  }

  const std::string& file_;
  const std::string& text_;
  std::filesystem::path folder_;
  const LoadLimits& limits_;
  const LeafCount& leafCount_;
  std::optional<std::string> streamedNames_;
  LoadBudget budget_;
  Scene scene_;
  std::unordered_map<std::string, std::uint32_t> materialIndex_;
  std::vector<MeshSpec> meshes_;
  std::unordered_map<std::string, std::uint32_t> meshIndex_;
  // glTF mesh entries, imported on first use, by mesh index; and where their materials start.
  std::unordered_map<std::uint32_t, GltfImport> gltfImports_;
  std::unordered_map<std::uint32_t, std::uint32_t> gltfMaterialBase_;
  // Per instance: its prototype within a glTF import (0 for every other mesh).
  std::vector<std::uint32_t> localPrototype_;
  std::unordered_map<std::string, std::uint32_t> listSource_;  // list pointer -> its source
  // The named groups being read: their depth and their entry in instanceNames.
  std::vector<std::pair<std::size_t, std::uint32_t>> openNames_;
};

}  // namespace

Scene loadSceneFromString(const std::string& text, const std::string& path,
                          const LoadLimits& limits) {
  const std::uint64_t documentBytes = estimateDocumentBytes(text);
  if (documentBytes > limits.maxBytes)
    throw ResourceError((path.empty() ? std::string("<string>") : path) + ": parsing needs about " +
                        formatBytes(documentBytes) + ", more than the " +
                        formatBytes(limits.maxBytes) + " available");
  // The instance list is not kept: its elements are counted here, and flattened by a second
  // parse once the meshes and materials they name are known.
  LeafCount leaves;
  const Json json = parseJsonDocument<Json>(
      text, path, StreamedArray<Json>{"instances", [&leaves](Json& element, std::size_t index) {
                                        countLeaves(listOf(element), index, leaves);
                                      }});
  Loader loader(path, text, limits, documentBytes, leaves);
  try {
    return loader.load(json);
  } catch (const PointerError& e) {
    if (e.file() != path) throw;  // a glTF file's own
    const std::string names = loader.streamedNames() && e.pointer().rfind("/instances/", 0) == 0
                                  ? *loader.streamedNames()
                                  : namesAlong(json, e.pointer());
    throw InputError(
        pointerLocation(path, text, e.pointer()) + (names.empty() ? "" : " \"" + names + "\""),
        e.message());
  }
}

Scene loadScene(const std::string& path, const LoadLimits& limits) {
  const FileStatus status = fileSource().status(path);
  if (!status.exists) throw InputError(path, "no such file");
  if (status.directory) throw InputError(path, "is a folder, not a scene file");
  // Half the budget: the text and the parsed document are in memory at once.
  return loadSceneFromString(readInputFile(path, limits.maxBytes / 2), path, limits);
}

}  // namespace covariant

namespace covariant {

namespace {

// `json` as the entry at `pointer`; syntax errors are located there too, the text having no file.
template <class Parse>
auto parseEntry(const std::string& json, const std::string& pointer, Parse&& parse) {
  Json value;
  try {
    value = Json::parse(json);
  } catch (const Json::parse_error& e) {
    throw InputError(pointer, std::string("not valid JSON: ") + e.what());
  }
  const std::string file;
  return parse(JsonNode(value, file, &pointer, ""));
}

}  // namespace

Camera parseCameraEntry(const std::string& json) {
  return parseEntry(json, "/camera", [](const JsonNode& node) { return parseCamera(node); });
}

glm::dvec3 parseBackgroundEntry(const std::string& json) {
  return parseEntry(json, "/background", [](const JsonNode& node) { return node.colour(); });
}

Light parseLightEntry(const std::string& json, std::size_t index, const std::string& folder,
                      const LoadLimits& limits, std::vector<std::string>* warnings) {
  return parseEntry(json, "/lights/" + std::to_string(index), [&](const JsonNode& node) {
    const std::string file;  // the budget keeps a reference
    LoadBudget budget(file, limits.maxBytes, 0);
    std::vector<std::string> dropped;
    LightFiles files{folder, budget, limits.maxBytes / 4, warnings ? *warnings : dropped};
    return parseLight(node, files);
  });
}

Material parseMaterialEntry(const std::string& name, const std::string& json,
                            const std::string& folder, const LoadLimits& limits) {
  return parseEntry(json, "/materials/" + escapePointerToken(name), [&](const JsonNode& node) {
    const std::string file;  // the budget keeps a reference
    LoadBudget budget(file, limits.maxBytes, 0);
    SceneTextures textures(folder, limits.maxBytes / 10, budget);
    return parseMaterial(name, node, textures);
  });
}

}  // namespace covariant
