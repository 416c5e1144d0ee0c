#include "transform_check.h"

#include <covariant/geometry/transform_class.h>

#include <cmath>
#include <sstream>

namespace covariant {

namespace {

// Beyond these a transform loses single precision in Embree; "absurd" rather than wrong.
constexpr double kMaxScale = 1e15;
constexpr double kMinScale = 1e-15;
constexpr double kMaxTranslation = 1e15;

std::string formatNumber(double x) {
  std::ostringstream out;
  out.precision(3);
  out << x;
  return out.str();
}

}  // namespace

std::string transformProblem(const Affine& m, const LoadLimits& limits, const std::string& what) {
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (!std::isfinite(m.A[c][r])) return what + " has a non-finite entry";
  for (int r = 0; r < 3; ++r) {
    if (!std::isfinite(m.t[r])) return what + " has a non-finite translation";
    if (std::abs(m.t[r]) > kMaxTranslation)
      return what + " translates further than " + formatNumber(kMaxTranslation);
  }
  const double det = glm::determinant(m.A);
  if (!std::isfinite(det)) return what + " is too large: its determinant overflows";
  const double condition = conditionNumber(m.A);
  if (det == 0.0) return what + " is singular (determinant 0)";
  if (!std::isfinite(condition)) {
    // A determinant of 1e-20 is not 0, but the smallest singular value is lost in rounding.
    const glm::dvec3 sv = singularValues(m.A);
    return what + " is singular to double precision: its smallest singular value " +
           formatNumber(sv.z) + " is within rounding error of 0 beside its largest, " +
           formatNumber(sv.x) + " (the condition number may be at most " +
           formatNumber(limits.maxConditionNumber) + ")";
  }
  if (!(condition <= limits.maxConditionNumber))
    return what + " is nearly singular: condition number " + formatNumber(condition) + " exceeds " +
           formatNumber(limits.maxConditionNumber);
  const glm::dvec3 sv = singularValues(m.A);
  if (sv.x > kMaxScale || sv.z < kMinScale)
    return what + " scales by " + formatNumber(sv.z) + " to " + formatNumber(sv.x) +
           ", outside the supported range " + formatNumber(kMinScale) + " to " +
           formatNumber(kMaxScale);
  return {};
}

}  // namespace covariant
