#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace covariant {

// The known name closest to a mistyped one, for "did you mean" hints: the fewest edits
// (insertions, deletions, substitutions, swaps of neighbours), at most about a third of the
// name's length; or the only name that the typed text begins. Empty when nothing is close.
std::optional<std::string> nearestName(std::string_view typed,
                                       const std::vector<std::string>& known);

// "(did you mean 'render'?)" when a known name is near the typed one, else "(known: render,
// info, ...)": the end of an "unknown name" message.
std::string nameHint(std::string_view typed, const std::vector<std::string>& known);

// "box, ball, cone": the names in order, at most `shown` of them ("..., (40 in all)" after).
std::string listNames(const std::vector<std::string>& names, std::size_t shown = 12);

}  // namespace covariant
