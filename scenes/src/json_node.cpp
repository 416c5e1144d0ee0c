#include "json_node.h"

#include <covariant/util/input_error.h>
#include <covariant/util/nearest_name.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

#include "json_document.h"
#include "pointer_error.h"

namespace covariant {

namespace {

constexpr double kMaxCoordinate = 1e15;
constexpr double kMaxColour = 1e6;

std::string joinKeys(std::initializer_list<std::string_view> keys) {
  std::string out;
  for (std::string_view k : keys) {
    if (!out.empty()) out += ", ";
    out += k;
  }
  return out;
}

}  // namespace

std::string inQuotes(std::string_view s) {
  return "\"" + std::string(s) + "\"";
}

std::string formatNumber(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

std::string JsonNode::location() const {
  return locationOf(*file_, pointer());
}

void JsonNode::fail(const std::string& message) const {
  throw PointerError(*file_, pointer(), message);
}

void JsonNode::failAtMember(std::string_view key, const std::string& message) const {
  throw PointerError(*file_, pointer() + "/" + escapePointerToken(key), message);
}

JsonNode JsonNode::child(std::string_view key, const Json& value) const {
  return JsonNode(value, *file_, prefix_, suffix_ + "/" + escapePointerToken(key));
}

JsonNode JsonNode::at(std::size_t index) const {
  return JsonNode((*value_)[index], *file_, prefix_, suffix_ + "/" + std::to_string(index));
}

std::optional<JsonNode> JsonNode::find(std::string_view key) const {
  const auto it = value_->find(std::string(key));
  if (it == value_->end()) return std::nullopt;
  return child(key, *it);
}

JsonNode JsonNode::at(std::string_view key) const {
  std::optional<JsonNode> node = find(key);
  if (!node) fail("missing required key " + inQuotes(key));
  return *node;
}

void JsonNode::expectObject(std::initializer_list<std::string_view> allowed) const {
  requireType(value_->is_object(), "an object");
  for (const auto& item : value_->items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
      const auto nearest =
          nearestName(item.key(), std::vector<std::string>(allowed.begin(), allowed.end()));
      child(item.key(), item.value())
          .fail("unknown key " + inQuotes(item.key()) + " (" +
                (nearest ? "did you mean " + inQuotes(*nearest) + "? " : std::string()) +
                "expected one of: " + joinKeys(allowed) + ")");
    }
  }
}

void JsonNode::requireTypeObject() const {
  requireType(value_->is_object(), "an object");
}

std::size_t JsonNode::arraySize() const {
  requireType(value_->is_array(), "an array");
  return value_->size();
}

std::size_t JsonNode::arraySize(std::size_t expected) const {
  const std::size_t n = arraySize();
  if (n != expected)
    fail("expected an array of " + std::to_string(expected) + " elements, got " +
         std::to_string(n));
  return n;
}

double JsonNode::number() const {
  requireType(value_->is_number(), "a number");
  const double x = value_->get<double>();
  if (!std::isfinite(x)) fail("number is out of range (not finite)");
  return x;
}

double JsonNode::number(double lo, double hi, std::string_view range) const {
  const double x = number();
  if (!(x >= lo && x <= hi))
    fail("expected a number " + std::string(range) + ", got " + formatNumber(x));
  return x;
}

int JsonNode::integer(int lo, int hi) const {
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
  if (!std::isfinite(x) || x != std::floor(x)) fail("expected an integer, got " + formatNumber(x));
  if (x < lo || x > hi) fail("expected an integer" + range + ", got " + formatNumber(x));
  return static_cast<int>(x);
}

bool JsonNode::boolean() const {
  requireType(value_->is_boolean(), "true or false");
  return value_->get<bool>();
}

const std::string& JsonNode::string() const {
  requireType(value_->is_string(), "a string");
  return value_->get_ref<const std::string&>();
}

glm::dvec3 JsonNode::vec3() const {
  arraySize(3);
  return {at(0).number(), at(1).number(), at(2).number()};
}

glm::dvec3 JsonNode::nonZeroVec3() const {
  const glm::dvec3 v = vec3();
  const double length = glm::length(v);
  if (!(length > 0.0)) fail("vector must be non-zero");
  if (!std::isfinite(length)) fail("vector is too long: its length overflows");
  return v;
}

glm::dvec3 JsonNode::point() const {
  arraySize(3);
  glm::dvec3 p;
  for (int i = 0; i < 3; ++i)
    p[i] = at(static_cast<std::size_t>(i)).number(-kMaxCoordinate, kMaxCoordinate, "within +-1e15");
  return p;
}

glm::dvec3 JsonNode::colour() const {
  arraySize(3);
  glm::dvec3 c;
  for (int i = 0; i < 3; ++i)
    c[i] = at(static_cast<std::size_t>(i)).number(0.0, kMaxColour, "in 0..1e6");
  return c;
}

void JsonNode::requireType(bool ok, const char* expected) const {
  if (!ok) fail(std::string("expected ") + expected + ", got " + value_->type_name());
}

std::string fileRelativeTo(const JsonNode& node, const std::filesystem::path& folder) {
  const std::string& relative = node.string();
  if (relative.empty()) node.fail("file name is empty");
  const std::filesystem::path p(relative);
  return (p.is_absolute() ? p : folder / p).string();
}

}  // namespace covariant
