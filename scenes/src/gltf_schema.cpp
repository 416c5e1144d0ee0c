#include "gltf_schema.h"

#include <covariant/util/input_error.h>

#include <cmath>
#include <map>
#include <set>

namespace covariant {

namespace {

using Json = nlohmann::json;

// RFC 6901: '~' and '/' in a key are escaped.
std::string pointerToken(const std::string& key) {
  std::string out;
  for (const char c : key) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return out;
}

// glTF-Validator reads JSON as JavaScript does, so 2.0 is an integer.
bool isInteger(const Json& value) {
  if (value.is_number_integer()) return true;
  if (!value.is_number_float()) return false;
  const double x = value.get<double>();
  return std::isfinite(x) && std::floor(x) == x;
}

std::string article(GltfType type) {
  switch (type) {
    case GltfType::kString:
      return "a string";
    case GltfType::kNumber:
      return "a number";
    case GltfType::kInteger:
      return "an integer";
    case GltfType::kBoolean:
      return "a boolean";
    case GltfType::kObject:
    case GltfType::kMap:
      return "an object";
    case GltfType::kArray:
      return "an array";
    case GltfType::kAny:
      break;
  }
  return "a value";
}

bool hasType(const Json& value, GltfType type) {
  switch (type) {
    case GltfType::kString:
      return value.is_string();
    case GltfType::kNumber:
      return value.is_number();
    case GltfType::kInteger:
      return isInteger(value);
    case GltfType::kBoolean:
      return value.is_boolean();
    case GltfType::kObject:
    case GltfType::kMap:
      return value.is_object();
    case GltfType::kArray:
      return value.is_array();
    case GltfType::kAny:
      break;
  }
  return true;
}

std::string plural(const std::string& noun, std::size_t n) {
  if (n == 1) return "1 " + noun;
  return std::to_string(n) + " " + (noun == "mesh" ? "meshes" : noun + "s");
}

std::string shown(const Json& value) {
  const std::string text = value.dump();
  return text.size() > 40 ? text.substr(0, 37) + "..." : text;
}

// 2 rather than 2.0.
std::string number(double x) {
  return std::floor(x) == x && std::abs(x) < 1e15 ? std::to_string(static_cast<long long>(x))
                                                  : Json(x).dump();
}

std::string rangeText(const GltfProperty& p) {
  const bool low = std::isfinite(p.minimum), high = std::isfinite(p.maximum);
  if (low && high && !p.exclusiveMinimum)
    return "from " + number(p.minimum) + " to " + number(p.maximum);
  std::string text = low ? (p.exclusiveMinimum ? "> " : ">= ") + number(p.minimum) : "";
  if (high) text += (low ? " and <= " : "<= ") + number(p.maximum);
  return text;
}

class SchemaCheck {
 public:
  SchemaCheck(const Json& document, const std::string& file)
      : doc_(document), file_(file), schema_(gltfSchema()) {
    for (const GltfObjectType& type : schema_.types) types_[type.name] = &type;
    for (const GltfExtensionSchema& e : schema_.extensions)
      extensions_[{e.host, e.extension}] = &type(e.objectType);
  }

  void run() { checkObject(doc_, "", schema_.types.front()); }

 private:
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    throw InputError(pointer.empty() ? file_ : file_ + ": " + pointer, message);
  }

  const GltfObjectType& type(const std::string& name) const { return *types_.at(name); }

  void checkObject(const Json& value, const std::string& pointer, const GltfObjectType& type) {
    if (!value.is_object()) fail(pointer, "expected an object, got " + shown(value));
    ancestors_.emplace_back(&type.name, &value);
    for (const GltfProperty& p : type.properties) {
      if (p.name == "*") {
        for (const auto& item : value.items())
          checkValue(item.value(), pointer + "/" + pointerToken(item.key()), p);
        continue;
      }
      const auto it = value.find(p.name);
      if (it == value.end()) {
        if (p.required) fail(pointer, "missing required key \"" + p.name + "\"");
        continue;
      }
      checkProperty(*it, pointer + "/" + p.name, p);
    }
    if (const auto it = value.find("extensions"); it != value.end())
      checkExtensions(*it, pointer + "/extensions", type.name);
    ancestors_.pop_back();
  }

  void checkExtensions(const Json& extensions, const std::string& pointer,
                       const std::string& host) {
    for (const auto& item : extensions.items()) {
      const std::string here = pointer + "/" + pointerToken(item.key());
      const auto known = extensions_.find({host, item.key()});
      if (known != extensions_.end())
        checkObject(item.value(), here, *known->second);
      else if (!item.value().is_object())
        fail(here, "expected an object, got " + shown(item.value()));
    }
  }

  void checkProperty(const Json& value, const std::string& pointer, const GltfProperty& p) {
    if (p.type == GltfType::kArray) return checkArray(value, pointer, p);
    if (p.type == GltfType::kMap) return checkMap(value, pointer, p);
    if (p.type == GltfType::kObject && !p.objectType.empty())
      return checkObject(value, pointer, type(p.objectType));
    checkValue(value, pointer, p);
  }

  void checkArray(const Json& value, const std::string& pointer, const GltfProperty& p) {
    if (!value.is_array()) fail(pointer, "expected an array, got " + shown(value));
    checkLength(value.size(), pointer, p);
    for (std::size_t i = 0; i < value.size(); ++i) {
      const Json& element = value[i];
      const std::string here = pointer + "/" + std::to_string(i);
      if (p.items == GltfType::kObject) {
        checkObject(element, here, type(p.objectType));
        continue;
      }
      // glTF-Validator names the array for a number of the wrong type, the element otherwise.
      if (!hasType(element, p.items) && p.reference.empty())
        fail(
            p.items == GltfType::kNumber ? pointer : here,
            "element " + std::to_string(i) + " is not " + article(p.items) + ": " + shown(element));
      checkScalar(element, here, p, p.items);
      if (p.uniqueItems)
        for (std::size_t k = 0; k < i; ++k)
          if (value[k] == element) fail(here, "duplicate of element " + std::to_string(k));
    }
  }

  void checkLength(std::size_t n, const std::string& pointer, const GltfProperty& p) const {
    if (!p.lengths.empty()) {
      for (const std::size_t length : p.lengths)
        if (n == length) return;
      fail(pointer, "expected an array of " + std::to_string(p.lengths.front()) +
                        " elements, got " + std::to_string(n));
    }
    if (n < p.minItems || n > p.maxItems)
      fail(pointer, n == 0
                        ? std::string("an empty array is not allowed")
                        : "expected " + std::to_string(p.minItems) + " to " +
                              std::to_string(p.maxItems) + " elements, got " + std::to_string(n));
  }

  void checkMap(const Json& value, const std::string& pointer, const GltfProperty& p) {
    if (!value.is_object()) fail(pointer, "expected an object, got " + shown(value));
    if (value.size() < p.minItems) fail(pointer, "an empty object is not allowed");
    for (const auto& item : value.items())
      checkScalar(item.value(), pointer + "/" + pointerToken(item.key()), p, p.items);
  }

  void checkValue(const Json& value, const std::string& pointer, const GltfProperty& p) {
    if (p.type == GltfType::kAny) return;
    checkScalar(value, pointer, p, p.type);
  }

  void checkScalar(const Json& value, const std::string& pointer, const GltfProperty& p,
                   GltfType type) {
    if (!p.reference.empty()) return checkIndex(value, pointer, p);
    if (!hasType(value, type)) fail(pointer, "expected " + article(type) + ", got " + shown(value));
    if (value.is_number()) checkNumber(value, pointer, p);
    if (!p.allowed.empty()) checkAllowed(value, pointer, p);
  }

  void checkNumber(const Json& value, const std::string& pointer, const GltfProperty& p) const {
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(pointer, "the number is not finite");
    const bool low = p.exclusiveMinimum ? x <= p.minimum : x < p.minimum;
    if (low || x > p.maximum)
      fail(pointer, "value " + shown(value) + " is out of range (expected " + rangeText(p) + ")");
    if (p.multipleOf > 0 && std::fmod(x, p.multipleOf) != 0)
      fail(pointer, "value " + shown(value) + " is not a multiple of " + number(p.multipleOf));
  }

  void checkAllowed(const Json& value, const std::string& pointer, const GltfProperty& p) const {
    std::string list;
    for (const Json& allowed : p.allowed) {
      if (value == allowed || (value.is_number() && allowed.is_number() &&
                               value.get<double>() == allowed.get<double>()))
        return;
      list += (list.empty() ? "" : ", ") + allowed.dump();
    }
    fail(pointer, "value " + shown(value) + " is not one of " + list);
  }

  void checkIndex(const Json& value, const std::string& pointer, const GltfProperty& p) const {
    if (!isInteger(value) || value.get<double>() < 0)
      fail(pointer, "expected an index (an integer >= 0), got " + shown(value));
    const std::size_t n = countOf(p.reference);
    const double i = value.get<double>();
    if (i >= double(n))
      fail(pointer, p.noun + " " + shown(value) + " does not exist (the file has " +
                        plural(p.noun, n) + ")");
  }

  // The size of the array an index refers to; 0 when it is absent.
  std::size_t countOf(const std::string& reference) const {
    const Json* target = nullptr;
    if (reference.front() == '@') {
      const std::size_t slash = reference.find('/');
      const std::string owner = reference.substr(1, slash - 1), key = reference.substr(slash + 1);
      for (auto it = ancestors_.rbegin(); it != ancestors_.rend() && !target; ++it)
        if (*it->first == owner && it->second->contains(key)) target = &it->second->at(key);
    } else if (const Json::json_pointer at(reference); doc_.contains(at)) {
      target = &doc_.at(at);
    }
    return target && target->is_array() ? target->size() : 0;
  }

  const Json& doc_;
  const std::string& file_;
  const GltfSchema& schema_;
  std::map<std::string, const GltfObjectType*> types_;
  std::map<std::pair<std::string, std::string>, const GltfObjectType*> extensions_;
  std::vector<std::pair<const std::string*, const Json*>> ancestors_;
};

}  // namespace

void checkGltfSchema(const nlohmann::json& document, const std::string& file) {
  SchemaCheck(document, file).run();
}

}  // namespace covariant
