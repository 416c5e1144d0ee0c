#include <covariant/scenes/scene_loader.h>

#include <covariant/geometry/shapes.h>
#include <covariant/geometry/transform_class.h>
#include <covariant/scenes/gltf_loader.h>
#include <covariant/scenes/input_error.h>
#include <covariant/scenes/input_file.h>
#include <covariant/scenes/obj_reader.h>

#include "transform_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <utility>
#include "text_location.h"

namespace covariant {

namespace {

// ordered_json keeps objects in file order, so prototypes and materials follow the file.
using Json = nlohmann::ordered_json;

constexpr int kMaxResolution = 16384;
constexpr long long kMaxPixels = 1LL << 26;
constexpr int kMaxSegments = 4096;
constexpr int kMaxBezierResolution = 2048;
// Leaf pointers of pathologically deep trees could need depth x leaves bytes.
constexpr std::size_t kMaxPointerBytes = std::size_t{1} << 30;
// Everything below is rendered in single precision: positions as far out as translations may
// go, and colours and intensities whose products (colour x intensity x albedo) stay finite.
constexpr double kMaxCoordinate = 1e15;
constexpr double kMaxColour = 1e6;
constexpr double kMaxIntensity = 1e12;
constexpr double kMaxShininess = 1e6;

std::string escapeToken(std::string_view token) {
  std::string out;
  out.reserve(token.size());
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string inQuotes(std::string_view s) {
  return "\"" + std::string(s) + "\"";
}

// Six significant digits: 640.5 must not read as 640 in "expected an integer, got 640.5".
std::string formatNumber(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

std::string joinKeys(std::initializer_list<std::string_view> keys) {
  std::string out;
  for (std::string_view k : keys) {
    if (!out.empty()) out += ", ";
    out += k;
  }
  return out;
}

std::string locationOf(const std::string& file, const std::string& pointer) {
  if (file.empty()) return pointer;
  return pointer.empty() ? file : file + ": " + pointer;
}

// nlohmann's text repeats its own position; keep only the description.
std::string parseErrorMessage(const std::string& what) {
  const std::size_t column = what.find("column ");
  const std::size_t colon = what.find(": ", column == std::string::npos ? 0 : column);
  if (column != std::string::npos && colon != std::string::npos) return what.substr(colon + 2);
  const std::size_t bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

// Builds the document from nlohmann's SAX events. Unlike json::parse it keeps the byte position
// of every error (number overflow included) and rejects duplicate keys, which nlohmann would
// silently overwrite. Iterative, so nesting depth is bounded by memory only.
class DomBuilder {
 public:
  Json root;
  std::optional<std::size_t> errorOffset;  // 0-based byte of the syntax error
  std::string errorMessage;
  std::optional<std::string> duplicatePointer;

  bool null() { return add(Json(nullptr)); }
  bool boolean(bool value) { return add(Json(value)); }
  bool number_integer(Json::number_integer_t value) { return add(Json(value)); }
  bool number_unsigned(Json::number_unsigned_t value) { return add(Json(value)); }
  bool number_float(Json::number_float_t value, const Json::string_t&) { return add(Json(value)); }
  bool string(Json::string_t& value) { return add(Json(std::move(value))); }
  bool binary(Json::binary_t& value) { return add(Json::binary(std::move(value))); }

  bool start_object(std::size_t) { return open(Json::object()); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(Json::string_t& key) {
    Json& object = *open_.back().container;
    if (object.contains(key)) {
      duplicatePointer = pointerOfOpen() + "/" + escapeToken(key);
      errorMessage = "duplicate key " + inQuotes(key);
      return false;
    }
    open_.back().key = key;
    slot_ = &object[key];
    return true;
  }

  bool parse_error(std::size_t position, const std::string& lastToken, const Json::exception& e) {
    // Overflowing numbers are reported after the token; point at its first character instead.
    const bool overflow = e.id == 406 && lastToken.size() <= position;
    errorOffset = overflow ? position - lastToken.size() : (position > 0 ? position - 1 : 0);
    errorMessage = parseErrorMessage(e.what());
    return false;
  }

 private:
  struct Open {
    Json* container;
    std::string key;  // objects: the key of the member being read
  };

  Json* place(Json&& value) {
    if (open_.empty()) {
      root = std::move(value);
      return &root;
    }
    Json& parent = *open_.back().container;
    if (parent.is_array()) {
      parent.push_back(std::move(value));
      return &parent.back();
    }
    *slot_ = std::move(value);
    return slot_;
  }

  bool add(Json&& value) {
    place(std::move(value));
    return true;
  }

  bool open(Json&& container) {
    // Pointers into a parent stay valid: it gains no members while this child is open.
    open_.push_back(Open{place(std::move(container)), {}});
    return true;
  }

  bool close() {
    open_.pop_back();
    return true;
  }

  std::string pointerOfOpen() const {
    std::string out;
    for (std::size_t i = 0; i + 1 < open_.size(); ++i) {
      const Json& c = *open_[i].container;
      out += "/" + (c.is_object() ? escapeToken(open_[i].key) : std::to_string(c.size() - 1));
    }
    return out;
  }

  std::vector<Open> open_;
  Json* slot_ = nullptr;
};

// A JSON value and where it is. The pointer is a shared prefix plus a short suffix, so that
// nodes deep inside nested groups do not copy their long pointers.
class Node {
 public:
  Node(const Json& value, const std::string& file, const std::string* prefix, std::string suffix)
      : value_(&value), file_(&file), prefix_(prefix), suffix_(std::move(suffix)) {}

  const Json& json() const { return *value_; }
  std::string pointer() const { return (prefix_ ? *prefix_ : std::string()) + suffix_; }
  std::string location() const { return locationOf(*file_, pointer()); }

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(location(), message);
  }

  Node child(std::string_view key, const Json& value) const {
    return Node(value, *file_, prefix_, suffix_ + "/" + escapeToken(key));
  }

  // Requires an object whose keys are all in `allowed`.
  void expectObject(std::initializer_list<std::string_view> allowed) const {
    requireType(value_->is_object(), "an object");
    for (const auto& item : value_->items()) {
      if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
        child(item.key(), item.value())
            .fail("unknown key " + inQuotes(item.key()) +
                  " (expected one of: " + joinKeys(allowed) + ")");
    }
  }

  void requireTypeObject() const { requireType(value_->is_object(), "an object"); }

  std::optional<Node> find(std::string_view key) const {
    const auto it = value_->find(std::string(key));
    if (it == value_->end()) return std::nullopt;
    return child(key, *it);
  }

  Node at(std::string_view key) const {
    std::optional<Node> node = find(key);
    if (!node) fail("missing required key " + inQuotes(key));
    return *node;
  }

  Node at(std::size_t index) const {
    return Node((*value_)[index], *file_, prefix_, suffix_ + "/" + std::to_string(index));
  }

  std::size_t arraySize() const {
    requireType(value_->is_array(), "an array");
    return value_->size();
  }

  std::size_t arraySize(std::size_t expected) const {
    const std::size_t n = arraySize();
    if (n != expected)
      fail("expected an array of " + std::to_string(expected) + " elements, got " +
           std::to_string(n));
    return n;
  }

  double number() const {
    requireType(value_->is_number(), "a number");
    const double x = value_->get<double>();
    if (!std::isfinite(x)) fail("number is out of range (not finite)");
    return x;
  }

  double number(double lo, double hi, std::string_view range) const {
    const double x = number();
    if (!(x >= lo && x <= hi))
      fail("expected a number " + std::string(range) + ", got " + formatNumber(x));
    return x;
  }

  int integer(int lo, int hi) const {
    requireType(value_->is_number(), "an integer");
    const std::string range = " in " + std::to_string(lo) + ".." + std::to_string(hi);
    if (value_->is_number_unsigned()) {
      const auto x = value_->get<std::uint64_t>();
      if (x < static_cast<std::uint64_t>(std::max(lo, 0)) || x > static_cast<std::uint64_t>(hi))
        fail("expected an integer" + range + ", got " + std::to_string(x));
      return static_cast<int>(x);
    }
    if (value_->is_number_integer()) {
      const auto x = value_->get<std::int64_t>();
      if (x < lo || x > hi) fail("expected an integer" + range + ", got " + std::to_string(x));
      return static_cast<int>(x);
    }
    const double x = value_->get<double>();
    if (!std::isfinite(x) || x != std::floor(x))
      fail("expected an integer, got " + formatNumber(x));
    if (x < lo || x > hi) fail("expected an integer" + range + ", got " + formatNumber(x));
    return static_cast<int>(x);
  }

  bool boolean() const {
    requireType(value_->is_boolean(), "true or false");
    return value_->get<bool>();
  }

  const std::string& string() const {
    requireType(value_->is_string(), "a string");
    return value_->get_ref<const std::string&>();
  }

  glm::dvec3 vec3() const {
    arraySize(3);
    return {at(0).number(), at(1).number(), at(2).number()};
  }

  // A position: every coordinate within +-kMaxCoordinate.
  glm::dvec3 point() const {
    arraySize(3);
    glm::dvec3 p;
    for (int i = 0; i < 3; ++i)
      p[i] =
          at(static_cast<std::size_t>(i)).number(-kMaxCoordinate, kMaxCoordinate, "within +-1e15");
    return p;
  }

  glm::dvec3 nonZeroVec3() const {
    const glm::dvec3 v = vec3();
    const double length = glm::length(v);
    if (!(length > 0.0)) fail("vector must be non-zero");
    if (!std::isfinite(length)) fail("vector is too long: its length overflows");
    return v;
  }

  glm::dvec3 colour() const {
    arraySize(3);
    glm::dvec3 c;
    for (int i = 0; i < 3; ++i)
      c[i] = at(static_cast<std::size_t>(i)).number(0.0, kMaxColour, "in 0..1e6");
    return c;
  }

 private:
  void requireType(bool ok, const char* expected) const {
    if (!ok) fail(std::string("expected ") + expected + ", got " + value_->type_name());
  }

  const Json* value_;
  const std::string* file_;
  const std::string* prefix_;
  std::string suffix_;
};

Camera parseCamera(const Node& node) {
  node.expectObject({"eye", "look_at", "up", "fov_y_deg", "resolution"});
  Camera camera;
  camera.eye = node.at("eye").point();
  const Node lookAt = node.at("look_at");
  camera.lookAt = lookAt.point();
  const double distance = glm::length(camera.lookAt - camera.eye);
  if (!(distance > 0.0)) lookAt.fail("look_at must differ from eye");
  if (!std::isfinite(distance)) lookAt.fail("eye and look_at are too far apart");
  std::optional<Node> up = node.find("up");
  if (up) camera.up = up->nonZeroVec3();
  const glm::dvec3 f = (camera.lookAt - camera.eye) / distance;
  if (glm::length(glm::cross(f, glm::normalize(camera.up))) < 1e-9) {
    if (up) up->fail("up is parallel to the view direction");
    node.fail("the view direction is vertical, parallel to the default up [0, 1, 0]; give \"up\"");
  }
  if (auto fov = node.find("fov_y_deg")) {
    camera.fovYDeg = fov->number();
    if (!(camera.fovYDeg > 0.0 && camera.fovYDeg < 180.0))
      fov->fail("fov_y_deg must be between 0 and 180 (exclusive), got " +
                formatNumber(camera.fovYDeg));
  }
  if (auto resolution = node.find("resolution")) {
    resolution->arraySize(2);
    camera.width = resolution->at(0).integer(1, kMaxResolution);
    camera.height = resolution->at(1).integer(1, kMaxResolution);
    if (static_cast<long long>(camera.width) * camera.height > kMaxPixels)
      resolution->fail("resolution has more than 2^26 pixels");
  }
  return camera;
}

double intensityOf(const Node& node) {
  return node.number(0.0, kMaxIntensity, "in 0..1e12");
}

Light parseLight(const Node& node) {
  node.requireTypeObject();
  Light light;
  const Node type = node.at("type");
  const std::string& name = type.string();
  if (name == "directional") {
    node.expectObject({"type", "direction", "color", "intensity", "shadows"});
    light.type = LightType::kDirectional;
    light.direction = glm::normalize(node.at("direction").nonZeroVec3());
  } else if (name == "point") {
    node.expectObject({"type", "position", "color", "intensity", "shadows"});
    light.type = LightType::kPoint;
    light.position = node.at("position").point();
  } else if (name == "ambient") {
    node.expectObject({"type", "color", "intensity"});
    light.type = LightType::kAmbient;
  } else {
    type.fail("unknown light type " + inQuotes(name) + " (expected directional, point or ambient)");
  }
  if (auto color = node.find("color")) light.color = color->colour();
  if (auto intensity = node.find("intensity")) light.intensity = intensityOf(*intensity);
  if (auto shadows = node.find("shadows")) light.shadows = shadows->boolean();
  return light;
}

Material parseMaterial(const std::string& name, const Node& node) {
  Material material;
  material.name = name;
  node.requireTypeObject();
  std::string type = "diffuse";
  if (auto t = node.find("type")) {
    type = t->string();
    if (type != "diffuse" && type != "phong")
      t->fail("unknown material type " + inQuotes(type) + " (expected diffuse or phong)");
  }
  if (type == "diffuse") {
    node.expectObject({"type", "albedo"});
  } else {
    node.expectObject({"type", "albedo", "specular", "shininess"});
    material.type = MaterialType::kPhong;
    if (auto s = node.find("specular")) material.specular = s->colour();
    if (auto s = node.find("shininess")) {
      material.shininess = s->number(0.0, kMaxShininess, "in (0, 1e6]");
      // An exponent of 0 is no highlight but a step: specular wherever n.h > 0.
      if (material.shininess == 0.0) s->fail("expected a number in (0, 1e6], got 0");
    }
  }
  if (auto albedo = node.find("albedo")) material.albedo = albedo->colour();
  return material;
}

// kFile is an OBJ file; a kGltf entry is a whole glTF scene, expanded into instances.
enum class MeshSource { kCube, kSphere, kPlane, kBezierPatch, kEllipsoidExact, kFile, kGltf };

struct MeshSpec {
  std::string name;
  std::string pointer;
  MeshSource source = MeshSource::kCube;
  int around = 64, down = 32;
  std::array<glm::dvec3, 16> controlPoints{};
  int resolution = 16;
  std::string file;  // resolved against the scene's folder
};

// "12.5 MiB", "3.0 GiB": sizes in ResourceError messages.
std::string mebibytes(std::uint64_t bytes) {
  static const char* const kUnits[] = {"MiB", "GiB", "TiB", "PiB", "EiB"};
  double x = double(bytes) / double(1 << 20);
  std::size_t unit = 0;
  for (; x >= 1024.0 && unit + 1 < std::size(kUnits); ++unit) x /= 1024.0;
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << x << " " << kUnits[unit];
  return out.str();
}

std::uint64_t saturatingAdd(std::uint64_t a, std::uint64_t b) {
  return a > std::numeric_limits<std::uint64_t>::max() - b
             ? std::numeric_limits<std::uint64_t>::max()
             : a + b;
}

// Upper bound of nlohmann's document for `text`: a container costs a heap block and a slot, a
// member or element its slot with the vectors' growth slack, a string its own block.
std::uint64_t estimateDocumentBytes(const std::string& text) {
  std::uint64_t containers = 0, members = 0, elements = 0, quotes = 0;
  for (const char c : text) {
    containers += c == '{' || c == '[';
    members += c == ':';
    elements += c == ',';
    quotes += c == '"';
  }
  return text.size() + 64 * containers + 96 * members + 32 * elements + 24 * quotes;
}

bool hasExtension(const std::string& path, std::string_view extension) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == extension;
}

MeshSpec parseMesh(const std::string& name, const Node& node, const std::filesystem::path& folder) {
  MeshSpec spec;
  spec.name = name;
  spec.pointer = node.pointer();
  node.requireTypeObject();
  const bool hasShape = node.json().contains("shape"), hasFile = node.json().contains("file");
  if (hasShape == hasFile) node.fail("a mesh needs exactly one of \"shape\" or \"file\"");
  if (hasFile) {
    node.expectObject({"file"});
    const Node file = node.at("file");
    const std::string& relative = file.string();
    if (relative.empty()) file.fail("file name is empty");
    const bool gltf = isGltfPath(relative);
    if (!gltf && !hasExtension(relative, ".obj"))
      file.fail("unsupported mesh format (expected .obj, .gltf or .glb)");
    const std::filesystem::path p(relative);
    spec.file = (p.is_absolute() ? p : folder / p).string();
    spec.source = gltf ? MeshSource::kGltf : MeshSource::kFile;
    return spec;
  }
  const Node shape = node.at("shape");
  const std::string& kind = shape.string();
  if (kind == "cube") {
    node.expectObject({"shape"});
    spec.source = MeshSource::kCube;
  } else if (kind == "plane") {
    node.expectObject({"shape"});
    spec.source = MeshSource::kPlane;
  } else if (kind == "ellipsoid-exact") {
    node.expectObject({"shape"});
    spec.source = MeshSource::kEllipsoidExact;
  } else if (kind == "sphere") {
    node.expectObject({"shape", "segments"});
    spec.source = MeshSource::kSphere;
    if (auto segments = node.find("segments")) {
      segments->arraySize(2);
      spec.around = segments->at(0).integer(3, kMaxSegments);
      spec.down = segments->at(1).integer(2, kMaxSegments);
    }
  } else if (kind == "bezier-patch") {
    node.expectObject({"shape", "control_points", "resolution"});
    spec.source = MeshSource::kBezierPatch;
    spec.controlPoints = defaultBezierControlPoints();
    if (auto points = node.find("control_points")) {
      points->arraySize(16);
      for (std::size_t i = 0; i < 16; ++i) spec.controlPoints[i] = points->at(i).point();
    }
    if (auto resolution = node.find("resolution"))
      spec.resolution = resolution->integer(1, kMaxBezierResolution);
  } else {
    shape.fail("unknown shape " + inQuotes(kind) +
               " (expected cube, sphere, plane, bezier-patch or ellipsoid-exact)");
  }
  return spec;
}

// `maxFileBytes` caps what an OBJ file may hold (input_file.h).
Prototype buildPrototype(const MeshSpec& spec, const std::string& file,
                         std::uint64_t maxFileBytes) {
  Prototype prototype;
  prototype.name = spec.name;
  switch (spec.source) {
    case MeshSource::kCube:
      prototype.mesh = makeCube();
      break;
    case MeshSource::kSphere:
      prototype.mesh = makeSphere(spec.around, spec.down);
      break;
    case MeshSource::kPlane:
      prototype.mesh = makePlane();
      break;
    case MeshSource::kBezierPatch:
      prototype.mesh = makeBezierPatch(spec.controlPoints, spec.resolution);
      prototype.skippedDegenerate = removeDegenerateTriangles(prototype.mesh);
      break;
    case MeshSource::kEllipsoidExact:
      prototype.kind = PrototypeKind::kAnalyticSphere;
      break;
    case MeshSource::kFile:
      try {
        ObjReadResult result = readObj(spec.file, maxFileBytes);
        prototype.mesh = std::move(result.mesh);
        prototype.skippedDegenerate = result.skippedDegenerate;
      } catch (const InputError& e) {
        throw InputError(locationOf(file, spec.pointer + "/file"), e.what());
      } catch (const ResourceError& e) {
        throw ResourceError(locationOf(file, spec.pointer + "/file") + ": " + e.what());
      }
      break;
    case MeshSource::kGltf:  // several prototypes: Loader::buildPrototypes takes the import's
      break;
  }
  return prototype;
}

// What building a mesh allocates: positions and normals (24 bytes a vertex), indices (12 a
// triangle), doubled for the vectors' growth; an OBJ file about ten times its size (the text,
// tinyobjloader's copy and attributes, the mesh).
std::uint64_t estimateMeshBytes(const MeshSpec& spec) {
  auto grid = [](std::uint64_t across, std::uint64_t down) {
    return 2 * ((across + 1) * (down + 1) * 24 + 2 * across * down * 12);
  };
  switch (spec.source) {
    case MeshSource::kSphere:
      return grid(std::uint64_t(spec.around), std::uint64_t(spec.down));
    case MeshSource::kBezierPatch:
      return grid(std::uint64_t(spec.resolution), std::uint64_t(spec.resolution));
    case MeshSource::kFile: {
      std::error_code ec;
      const std::uintmax_t size = std::filesystem::file_size(spec.file, ec);
      return ec ? 0 : std::uint64_t{size} * 10;
    }
    default:
      return 4096;  // cube, plane, analytic sphere; glTF imports have their own GltfLimits
  }
}

Affine parseOperation(const Node& op) {
  op.expectObject({"translate", "rotate", "scale", "shear", "matrix"});
  if (op.json().size() != 1)
    op.fail("a transform operation has exactly one key, got " + std::to_string(op.json().size()));
  const auto item = op.json().begin();
  const std::string& key = item.key();
  const Node arg = op.child(key, item.value());
  if (key == "translate") return translation(arg.vec3());
  if (key == "rotate") {
    arg.expectObject({"axis", "degrees"});
    const glm::dvec3 axis = arg.at("axis").nonZeroVec3();
    return rotation(axis, arg.at("degrees").number());
  }
  if (key == "scale") {
    glm::dvec3 factors;
    if (arg.json().is_number()) {
      factors = glm::dvec3(arg.number());
    } else if (arg.json().is_array()) {
      factors = arg.vec3();
    } else {
      arg.fail(std::string("expected a number or an array of 3 numbers, got ") +
               arg.json().type_name());
    }
    if (factors.x == 0.0 || factors.y == 0.0 || factors.z == 0.0)
      arg.fail("a zero scale factor makes the transform singular");
    return scaling(factors);
  }
  if (key == "shear") {
    static constexpr std::array<std::pair<std::string_view, std::pair<int, int>>, 6> kShears = {{
        {"xy", {0, 1}},
        {"xz", {0, 2}},
        {"yx", {1, 0}},
        {"yz", {1, 2}},
        {"zx", {2, 0}},
        {"zy", {2, 1}},
    }};
    arg.expectObject({"xy", "xz", "yx", "yz", "zx", "zy"});
    // All given factors act at once: A = I + sum of k E_target,source.
    Affine result;
    for (const auto& [name, axes] : kShears)
      if (auto k = arg.find(name))
        result.A += shearing(axes.first, axes.second, k->number()).A - glm::dmat3(1.0);
    return result;
  }
  // "matrix": row-major, 16 numbers with last row 0 0 0 1, or 12 numbers (3x4).
  const std::size_t n = arg.arraySize();
  if (n != 16 && n != 12) arg.fail("expected 16 or 12 numbers, got " + std::to_string(n));
  double m[16];
  for (std::size_t i = 0; i < n; ++i) m[i] = arg.at(i).number();
  if (n == 16 && !(m[12] == 0.0 && m[13] == 0.0 && m[14] == 0.0 && m[15] == 1.0))
    arg.fail("the last row of a 4x4 matrix must be 0 0 0 1, got " + formatNumber(m[12]) + " " +
             formatNumber(m[13]) + " " + formatNumber(m[14]) + " " + formatNumber(m[15]));
  Affine result;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) result.A[c][r] = m[4 * r + c];
    result.t[r] = m[4 * r + 3];
  }
  return result;
}

// Why a transform cannot be rendered, or empty if it can. `composed` says whether the matrix
// includes enclosing groups, for the message.
std::string sceneTransformProblem(const Affine& m, const LoadLimits& limits, bool composed) {
  const std::string what =
      composed ? "transform composed with the enclosing groups' transforms" : "transform";
  return transformProblem(m, limits, what);
}

// An omitted transform is the identity; a list composes as T1 * T2 * ... * Tn.
Affine parseOwnTransform(const Node& object, const LoadLimits& limits) {
  std::optional<Node> node = object.find("transform");
  if (!node) return Affine{};
  Affine m;
  if (node->json().is_array()) {
    const std::size_t n = node->arraySize();
    for (std::size_t i = 0; i < n; ++i) m = m * parseOperation(node->at(i));
  } else if (node->json().is_object()) {
    m = parseOperation(*node);
  } else {
    node->fail(std::string("expected a transform operation or a list of them, got ") +
               node->json().type_name());
  }
  if (std::string problem = sceneTransformProblem(m, limits, false); !problem.empty())
    node->fail(problem);
  return m;
}

struct Loader {
  const std::string& file;
  std::filesystem::path folder;
  const LoadLimits& limits;
  Scene scene;
  std::unordered_map<std::string, std::uint32_t> materialIndex;
  std::vector<MeshSpec> meshes;
  std::unordered_map<std::string, std::uint32_t> meshIndex;
  // glTF mesh entries, imported on first use, by mesh index; and where their materials start.
  std::unordered_map<std::uint32_t, GltfImport> gltfImports;
  std::unordered_map<std::uint32_t, std::uint32_t> gltfMaterialBase;
  // Per instance: its prototype within a glTF import (0 for every other mesh).
  std::vector<std::uint32_t> localPrototype;

  // Stands for "the glTF file's own materials" until addGltfInstances resolves it.
  static constexpr std::uint32_t kFileMaterials = std::numeric_limits<std::uint32_t>::max();

  void load(const Json& json) {
    const std::string empty;
    const Node root(json, file, &empty, "");
    root.expectObject({"camera", "lights", "materials", "meshes", "instances"});
    scene.path = file;
    scene.camera = parseCamera(root.at("camera"));
    if (auto lights = root.find("lights")) {
      const std::size_t n = lights->arraySize();
      for (std::size_t i = 0; i < n; ++i) scene.lights.push_back(parseLight(lights->at(i)));
    }
    if (auto materials = root.find("materials")) {
      materials->requireTypeObject();
      for (const auto& item : materials->json().items()) {
        materialIndex.emplace(item.key(), static_cast<std::uint32_t>(scene.materials.size()));
        scene.materials.push_back(
            parseMaterial(item.key(), materials->child(item.key(), item.value())));
      }
    }
    if (auto meshesNode = root.find("meshes")) {
      meshesNode->requireTypeObject();
      for (const auto& item : meshesNode->json().items()) {
        meshIndex.emplace(item.key(), static_cast<std::uint32_t>(meshes.size()));
        meshes.push_back(
            parseMesh(item.key(), meshesNode->child(item.key(), item.value()), folder));
      }
    }
    if (auto instances = root.find("instances")) {
      instances->arraySize();
      scene.instances.reserve(countLeaves(instances->json()));
      flattenInstances(instances->json());
    }
    buildPrototypes();
  }

  // Memory loading has committed to so far, by estimate, against LoadLimits::maxBytes.
  void commitBytes(std::uint64_t bytes, const std::string& pointer, const std::string& what) {
    committedBytes = saturatingAdd(committedBytes, bytes);
    if (committedBytes > limits.maxBytes)
      throw ResourceError(locationOf(file, pointer) + ": " + what + " needs about " +
                          mebibytes(committedBytes) + " in all, more than the " +
                          mebibytes(limits.maxBytes) + " available");
  }

  // Counts leaves without allocating for them, so that a huge scene fails before using memory.
  std::size_t countLeaves(const Json& instances) {
    struct Frame {
      const Json* items;
      std::size_t next;
      std::size_t pointerLength;
    };
    std::vector<Frame> stack{{&instances, 0, std::strlen("/instances")}};
    std::size_t leaves = 0, pointerBytes = 0;
    while (!stack.empty()) {
      Frame& top = stack.back();
      if (top.next == top.items->size()) {
        stack.pop_back();
        continue;
      }
      const std::size_t index = top.next++;
      const std::size_t length = top.pointerLength + 1 + std::to_string(index).size();
      const Json& item = (*top.items)[index];
      if (item.is_object()) {
        const auto group = item.find("group");
        if (group != item.end() && group->is_array()) {
          stack.push_back({&*group, 0, length + std::strlen("/group")});
          continue;
        }
      }
      ++leaves;
      pointerBytes += length;
    }
    if (leaves > limits.maxInstances)
      throw ResourceError(locationOf(file, "/instances") + ": the scene has " +
                          std::to_string(leaves) + " leaf instances, more than the limit of " +
                          std::to_string(limits.maxInstances));
    if (pointerBytes > kMaxPointerBytes)
      throw ResourceError(locationOf(file, "/instances") +
                          ": groups are nested too deeply for this many instances");
    commitBytes(std::uint64_t{leaves} * (sizeof(Instance) + 16) + pointerBytes, "/instances",
                "the " + std::to_string(leaves) + " leaf instances");
    return leaves;
  }

  // Depth-first in the order written, with an explicit stack: nesting depth is unbounded.
  void flattenInstances(const Json& instances) {
    struct Frame {
      const Json* items;
      std::size_t next;
      std::size_t pointerLength;
      Affine worldFromGroup;
    };
    std::string pointer = "/instances";
    std::vector<Frame> stack{{&instances, 0, pointer.size(), Affine{}}};
    while (!stack.empty()) {
      Frame& top = stack.back();
      if (top.next == top.items->size()) {
        stack.pop_back();
        continue;
      }
      const std::size_t index = top.next++;
      pointer.resize(top.pointerLength);
      pointer += '/';
      pointer += std::to_string(index);
      const Node node((*top.items)[index], file, &pointer, "");
      const bool nested = stack.size() > 1;
      node.requireTypeObject();
      if (node.json().contains("group")) {
        node.expectObject({"group", "transform"});
        const Affine own = parseOwnTransform(node, limits);
        const Affine composed = top.worldFromGroup * own;
        if (nested) checkComposed(composed, pointer);
        const Node group = node.at("group");
        group.arraySize();
        const Json* items = &group.json();
        pointer += "/group";
        stack.push_back({items, 0, pointer.size(), composed});  // invalidates `top`
        continue;
      }
      node.expectObject({"mesh", "material", "transform"});
      Instance instance;
      const Node mesh = node.at("mesh");
      const auto meshIt = meshIndex.find(mesh.string());
      if (meshIt == meshIndex.end()) mesh.fail("unknown mesh " + inQuotes(mesh.string()));
      instance.prototype = meshIt->second;  // a mesh index until buildPrototypes remaps it
      const bool gltf = meshes[meshIt->second].source == MeshSource::kGltf;
      if (auto material = node.find("material")) {
        const auto it = materialIndex.find(material->string());
        if (it == materialIndex.end())
          material->fail("unknown material " + inQuotes(material->string()));
        instance.material = it->second;
      } else {
        instance.material = gltf ? kFileMaterials : defaultMaterial();
      }
      const Affine own = parseOwnTransform(node, limits);
      instance.worldFromObject = top.worldFromGroup * own;
      if (nested) checkComposed(instance.worldFromObject, pointer);
      instance.pointer = pointer;
      if (gltf) {
        addGltfInstances(instance);
      } else {
        scene.instances.push_back(std::move(instance));
        localPrototype.push_back(0);
      }
    }
  }

  // A glTF mesh entry: the file's nodes become leaf instances composed under the referencing
  // instance's transform, with the file's materials unless the instance names one. The file's
  // cameras and lights are ignored.
  void addGltfInstances(const Instance& reference) {
    const std::uint32_t mesh = reference.prototype;
    const GltfImport& imported = gltfImport(mesh);
    if (imported.instances.size() >
        limits.maxInstances - std::min(limits.maxInstances, scene.instances.size()))
      throw ResourceError(locationOf(file, reference.pointer) +
                          ": the scene expands to more than " +
                          std::to_string(limits.maxInstances) + " leaf instances");
    const bool fileMaterials = reference.material == kFileMaterials;
    const std::uint32_t materialBase = fileMaterials ? gltfMaterials(mesh) : 0;
    for (const Instance& part : imported.instances) {
      Instance instance;
      instance.prototype = mesh;
      instance.material = fileMaterials ? materialBase + part.material : reference.material;
      instance.worldFromObject = reference.worldFromObject * part.worldFromObject;
      instance.pointer = reference.pointer + " (glTF " + part.pointer + ")";
      const std::string problem = transformProblem(instance.worldFromObject, limits,
                                                   "transform composed with glTF " + part.pointer);
      if (!problem.empty())
        throw InputError(locationOf(file, reference.pointer + "/transform"), problem);
      scene.instances.push_back(std::move(instance));
      localPrototype.push_back(part.prototype);
    }
  }

  const GltfImport& gltfImport(std::uint32_t mesh) {
    auto it = gltfImports.find(mesh);
    if (it != gltfImports.end()) return it->second;
    try {
      return gltfImports.emplace(mesh, importGltf(meshes[mesh].file, limits)).first->second;
    } catch (const InputError& e) {
      throw InputError(locationOf(file, meshes[mesh].pointer + "/file"), e.what());
    }
  }

  // The import's materials, added once per mesh entry and named "MESH/MATERIAL".
  std::uint32_t gltfMaterials(std::uint32_t mesh) {
    const auto it = gltfMaterialBase.find(mesh);
    if (it != gltfMaterialBase.end()) return it->second;
    const auto base = static_cast<std::uint32_t>(scene.materials.size());
    for (Material material : gltfImports.at(mesh).materials) {
      material.name = meshes[mesh].name + "/" + material.name;
      scene.materials.push_back(std::move(material));
    }
    gltfMaterialBase.emplace(mesh, base);
    return base;
  }

  void checkComposed(const Affine& m, const std::string& pointer) const {
    if (std::string problem = sceneTransformProblem(m, limits, true); !problem.empty())
      throw InputError(locationOf(file, pointer + "/transform"), problem);
  }

  // A grey diffuse material named "default", added only when an instance needs it.
  std::uint32_t defaultMaterial() {
    const auto it = materialIndex.find("default");
    if (it != materialIndex.end()) return it->second;
    const auto index = static_cast<std::uint32_t>(scene.materials.size());
    Material material;
    material.name = "default";
    scene.materials.push_back(material);
    materialIndex.emplace(material.name, index);
    return index;
  }

  // Only meshes that some instance uses become prototypes, in the order they are defined.
  void buildPrototypes() {
    constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> remap(meshes.size(), kUnused);
    for (const Instance& instance : scene.instances) remap[instance.prototype] = 0;
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      if (remap[i] != kUnused)
        commitBytes(estimateMeshBytes(meshes[i]), meshes[i].pointer, "building the meshes");
    }
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      if (remap[i] == kUnused) continue;
      remap[i] = static_cast<std::uint32_t>(scene.prototypes.size());
      if (meshes[i].source != MeshSource::kGltf) {
        // estimateMeshBytes charged ten bytes of mesh per byte of an OBJ file to the budget.
        scene.prototypes.push_back(buildPrototype(meshes[i], file, limits.maxBytes / 10));
        continue;
      }
      for (Prototype& prototype : gltfImports.at(static_cast<std::uint32_t>(i)).prototypes) {
        prototype.name = meshes[i].name + "/" + prototype.name;
        scene.prototypes.push_back(std::move(prototype));
      }
    }
    for (std::size_t k = 0; k < scene.instances.size(); ++k)
      scene.instances[k].prototype = remap[scene.instances[k].prototype] + localPrototype[k];
  }

  std::uint64_t committedBytes = 0;  // see commitBytes
};

Json parseJson(const std::string& text, const std::string& file) {
  DomBuilder builder;
  if (!Json::sax_parse(text, &builder)) {
    if (builder.duplicatePointer)
      throw InputError(locationOf(file, *builder.duplicatePointer), builder.errorMessage);
    throw InputError(textLocation(file, text, builder.errorOffset.value_or(text.size())),
                     builder.errorMessage);
  }
  return std::move(builder.root);
}

}  // namespace

Scene loadSceneFromString(const std::string& text, const std::string& path,
                          const LoadLimits& limits) {
  const std::uint64_t documentBytes = estimateDocumentBytes(text);
  if (documentBytes > limits.maxBytes)
    throw ResourceError((path.empty() ? std::string("<string>") : path) + ": parsing needs about " +
                        mebibytes(documentBytes) + ", more than the " + mebibytes(limits.maxBytes) +
                        " available");
  const Json json = parseJson(text, path);
  std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (folder.empty()) folder = ".";
  Loader loader{path, folder, limits, {}, {}, {}, {}, {}, {}, {}};
  loader.committedBytes = documentBytes;
  loader.load(json);
  return std::move(loader.scene);
}

Scene loadScene(const std::string& path, const LoadLimits& limits) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(status))
    throw InputError(path, "is a folder, not a scene file");
  // Half the budget: the text and the parsed document are in memory at once.
  return loadSceneFromString(readInputFile(path, limits.maxBytes / 2), path, limits);
}

}  // namespace covariant
