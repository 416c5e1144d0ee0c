#pragma once

// Library parsers report a bad value without knowing which flag carried it; the command adds it.

#include <covariant/util/input_error.h>

#include <string>

namespace covariant {

// Runs `parse` and returns its result; an InputError without a location is re-thrown at `option`.
template <class Parse>
auto parseOptionValue(const std::string& option, Parse parse) {
  try {
    return parse();
  } catch (const InputError& e) {
    if (!e.location().empty()) throw;
    throw InputError(option, e.what());
  }
}

}  // namespace covariant
