#pragma once

// A typed cursor over a scene document: a JSON value, where it is (FILE: /json/pointer), and the
// checks that turn it into numbers, strings and vectors or fail there with InputError.

#include <filesystem>
#include <glm/glm.hpp>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace covariant {

// ordered_json keeps objects in file order, so prototypes and materials follow the file.
using Json = nlohmann::ordered_json;

// "\"text\"", for messages.
std::string inQuotes(std::string_view s);

// Six significant digits: 640.5 must not read as 640 in "expected an integer, got 640.5".
std::string formatNumber(double x);

// The pointer is a shared prefix plus a short suffix, so that nodes deep inside nested groups do
// not copy their long pointers; the prefix and the file must outlive the node.
class JsonNode {
 public:
  JsonNode(const Json& value, const std::string& file, const std::string* prefix,
           std::string suffix)
      : value_(&value), file_(&file), prefix_(prefix), suffix_(std::move(suffix)) {}

  const Json& json() const { return *value_; }
  std::string pointer() const { return (prefix_ ? *prefix_ : std::string()) + suffix_; }
  std::string location() const;
  [[noreturn]] void fail(const std::string& message) const;
  // Fails at member `key`, present or not. The pointer is built only here: a node nested
  // 100,000 deep has a pointer of about a megabyte.
  [[noreturn]] void failAtMember(std::string_view key, const std::string& message) const;

  JsonNode child(std::string_view key, const Json& value) const;
  JsonNode at(std::size_t index) const;
  // The member, or nothing; at(key) fails when it is missing.
  std::optional<JsonNode> find(std::string_view key) const;
  JsonNode at(std::string_view key) const;

  // Requires an object whose keys are all in `allowed`.
  void expectObject(std::initializer_list<std::string_view> allowed) const;
  void requireTypeObject() const;
  std::size_t arraySize() const;
  std::size_t arraySize(std::size_t expected) const;

  double number() const;  // finite
  // Within [lo, hi]; `range` says so in the message ("in 0..1e6").
  double number(double lo, double hi, std::string_view range) const;
  int integer(int lo, int hi) const;
  bool boolean() const;
  const std::string& string() const;
  glm::dvec3 vec3() const;
  glm::dvec3 nonZeroVec3() const;  // of finite, non-zero length
  // A position: every coordinate within +-1e15, as far out as single precision in Embree goes.
  glm::dvec3 point() const;
  // A colour: every channel in 0..1e6, so that colour x intensity x albedo stays finite.
  glm::dvec3 colour() const;

 private:
  void requireType(bool ok, const char* expected) const;

  const Json* value_;
  const std::string* file_;
  const std::string* prefix_;
  std::string suffix_;
};

// The file a string node names, relative to `folder` unless absolute (mesh files, textures);
// an empty name fails at the node.
std::string fileRelativeTo(const JsonNode& node, const std::filesystem::path& folder);

}  // namespace covariant
