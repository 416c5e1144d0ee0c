#pragma once

// The glTF 2.0 JSON schema (and the schemas of the extensions the importer reads) as a table,
// and the check of a document against it. Every property the schema defines is checked for type
// and range, used by the importer or not, at the JSON pointer glTF-Validator reports.

#include <cstddef>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace covariant {

enum class GltfType { kString, kNumber, kInteger, kBoolean, kObject, kArray, kMap, kAny };

// One property of a schema object. For arrays, `items` and the bounds describe the elements;
// for kMap (an object of named values, like a primitive's attributes) they describe the values.
struct GltfProperty {
  std::string name;
  GltfType type = GltfType::kAny;
  GltfType items = GltfType::kAny;
  std::string objectType;  // kObject, or the objects in a kArray / kMap
  // An index property: the array it indexes, a pointer from the root ("/nodes") or, after '@',
  // a member of the nearest enclosing object of a type ("@animation/samplers").
  std::string reference;
  std::string noun;  // what one indexed element is called in messages ("node")
  double minimum = -std::numeric_limits<double>::infinity();
  double maximum = std::numeric_limits<double>::infinity();
  bool exclusiveMinimum = false;
  double multipleOf = 0.0;
  std::vector<nlohmann::json> allowed;  // an enum
  std::vector<std::size_t> lengths;     // allowed array lengths; empty: any within the bounds
  std::size_t minItems = 0;
  std::size_t maxItems = std::numeric_limits<std::size_t>::max();
  bool uniqueItems = false;
  bool required = false;

  GltfProperty& require() { return required = true, *this; }
  GltfProperty& range(double lo, double hi) { return minimum = lo, maximum = hi, *this; }
  GltfProperty& atLeast(double lo) { return minimum = lo, *this; }
  GltfProperty& above(double lo) { return minimum = lo, exclusiveMinimum = true, *this; }
  GltfProperty& among(std::vector<nlohmann::json> values) {
    return allowed = std::move(values), *this;
  }
  GltfProperty& sized(std::vector<std::size_t> n) { return lengths = std::move(n), *this; }
  GltfProperty& count(std::size_t lo, std::size_t hi = std::numeric_limits<std::size_t>::max()) {
    return minItems = lo, maxItems = hi, *this;
  }
  GltfProperty& unique() { return uniqueItems = true, *this; }
  GltfProperty& multiple(double m) { return multipleOf = m, *this; }
};

struct GltfObjectType {
  std::string name;  // "node", "textureInfo", "KHR_texture_transform"
  std::vector<GltfProperty> properties;
};

// An extension whose object the schema table describes, where it may appear.
struct GltfExtensionSchema {
  std::string host;       // the object type that holds it in "extensions"
  std::string extension;  // "KHR_texture_transform"
  std::string objectType;
};

struct GltfSchema {
  std::vector<GltfObjectType> types;  // types[0] is the root, "glTF"
  std::vector<GltfExtensionSchema> extensions;
};

// The table (gltf_schema_table.cpp).
const GltfSchema& gltfSchema();

// Throws InputError "FILE: /pointer" at the first violation of the schema: a property of the
// wrong type, out of range, not among its enum, an array of the wrong length or with duplicate
// elements, a missing required property, or an index that refers to nothing.
void checkGltfSchema(const nlohmann::json& document, const std::string& file);

}  // namespace covariant
