#include <covariant/util/nearest_name.h>

#include <algorithm>
#include <cstddef>
#include <limits>

namespace covariant {

namespace {

// Optimal string alignment distance: Levenshtein plus swaps of neighbouring characters.
std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// Names are short; a typed text far longer than any of them is not worth comparing.
constexpr std::size_t kMaxCompared = 256;

}  // namespace

std::optional<std::string> nearestName(std::string_view typed,
                                       const std::vector<std::string>& known) {
  if (typed.empty() || typed.size() > kMaxCompared) return std::nullopt;
  const std::size_t allowed = std::max<std::size_t>(1, typed.size() / 3);
  std::optional<std::string> best;
  std::size_t bestDistance = std::numeric_limits<std::size_t>::max();
  std::vector<const std::string*> extending;  // names that begin with the typed text
  for (const std::string& name : known) {
    if (name.size() > kMaxCompared || name == typed) continue;
    if (name.compare(0, typed.size(), typed) == 0) extending.push_back(&name);
    const std::size_t distance = editDistance(typed, name);
    if (distance <= allowed && distance < bestDistance) {
      best = name;
      bestDistance = distance;
    }
  }
  if (!best && extending.size() == 1) best = *extending.front();
  return best;
}

std::string listNames(const std::vector<std::string>& names, std::size_t shown) {
  std::string list;
  for (std::size_t i = 0; i < names.size() && i < shown; ++i) list += (i ? ", " : "") + names[i];
  if (names.size() > shown) list += ", ... (" + std::to_string(names.size()) + " in all)";
  return list;
}

std::string nameHint(std::string_view typed, const std::vector<std::string>& known) {
  const auto nearest = nearestName(typed, known);
  return nearest ? "(did you mean '" + *nearest + "'?)" : "(known: " + listNames(known) + ")";
}

}  // namespace covariant
