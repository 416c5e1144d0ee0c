#pragma once

#include <stdexcept>
#include <string>

namespace covariant {

// A user error: bad scene, bad mesh file, bad command line. `location()` says where:
// `FILE:LINE:COL` for syntax, `FILE:LINE:COL: /json/pointer` for meaning in a scene file
// (`FILE: /json/pointer` in a glTF file). The command exits with 2.
class InputError : public std::runtime_error {
 public:
  InputError(std::string location, const std::string& message)
      : std::runtime_error(location.empty() ? message : location + ": " + message),
        location_(std::move(location)) {}
  const std::string& location() const { return location_; }

 private:
  std::string location_;
};

// The machine cannot do the work: out of memory, a scene too large. The command exits with 3.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace covariant
