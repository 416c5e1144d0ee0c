#include "transform_grammar.h"

#include <covariant/util/input_error.h>

#include <array>
#include <optional>
#include <string_view>
#include <utility>

#include "json_document.h"
#include "transform_check.h"

namespace covariant {

namespace {

Affine parseRotation(const JsonNode& arg) {
  arg.expectObject({"axis", "degrees"});
  const glm::dvec3 axis = arg.at("axis").nonZeroVec3();
  return rotation(axis, arg.at("degrees").number());
}

Affine parseScale(const JsonNode& arg) {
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

Affine parseShear(const JsonNode& arg) {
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

// Row-major, 16 numbers with last row 0 0 0 1, or 12 numbers (3x4).
Affine parseMatrix(const JsonNode& arg) {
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

Affine parseOperation(const JsonNode& op) {
  op.expectObject({"translate", "rotate", "scale", "shear", "matrix"});
  if (op.json().size() != 1)
    op.fail("a transform operation has exactly one key, got " + std::to_string(op.json().size()));
  const auto item = op.json().begin();
  const std::string& key = item.key();
  const JsonNode arg = op.child(key, item.value());
  if (key == "translate") return translation(arg.vec3());
  if (key == "rotate") return parseRotation(arg);
  if (key == "scale") return parseScale(arg);
  if (key == "shear") return parseShear(arg);
  return parseMatrix(arg);
}

}  // namespace

Affine parseOwnTransform(const JsonNode& object, const LoadLimits& limits) {
  std::optional<JsonNode> node = object.find("transform");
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
  if (std::string problem = transformProblem(m, limits, "transform"); !problem.empty())
    node->fail(problem);
  return m;
}

void checkComposedTransform(const Affine& m, const LoadLimits& limits, const JsonNode& object) {
  const std::string problem =
      transformProblem(m, limits, "transform composed with the enclosing groups' transforms");
  if (!problem.empty()) object.failAtMember("transform", problem);
}

}  // namespace covariant
