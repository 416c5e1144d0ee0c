#pragma once

#include <stdexcept>

namespace covariant {

// Thrown when RenderSettings::cancel becomes true; the command exits without writing anything.
class RenderCancelled : public std::runtime_error {
 public:
  RenderCancelled() : std::runtime_error("render interrupted") {}
};

}  // namespace covariant
