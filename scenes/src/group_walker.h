#pragma once

// The one walk of a scene's instance tree: "instances" and the nested "group" lists under it,
// depth-first in the order written, with an explicit stack so that nesting depth is unbounded.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "json_node.h"

namespace covariant {

// Calls visit(entry, pointer, enclosing, depth, inner) for every entry, `pointer` being its JSON
// pointer and `depth` 0 at the top level. A group returns its list and sets `inner`, the State
// that its entries see as `enclosing`; a leaf returns nullptr. `instances` may be a part of the
// list that starts at its element `firstIndex` (one streamed element at a time).
template <class State, class Visit>
void walkGroups(const Json& instances, State root, Visit&& visit, std::size_t firstIndex = 0) {
  struct Frame {
    const Json* items;
    std::size_t next;
    std::size_t pointerLength;
    State state;
  };
  std::string pointer = "/instances";
  std::vector<Frame> stack;
  stack.push_back(Frame{&instances, 0, pointer.size(), std::move(root)});
  while (!stack.empty()) {
    Frame& top = stack.back();
    if (top.next == top.items->size()) {
      stack.pop_back();
      continue;
    }
    const std::size_t index = top.next++;
    pointer.resize(top.pointerLength);
    pointer += '/';
    pointer += std::to_string(stack.size() == 1 ? firstIndex + index : index);
    State inner{};
    const Json* group = visit((*top.items)[index], pointer, top.state, stack.size() - 1, inner);
    if (!group) continue;
    pointer += "/group";
    stack.push_back(Frame{group, 0, pointer.size(), std::move(inner)});  // invalidates `top`
  }
}

}  // namespace covariant
