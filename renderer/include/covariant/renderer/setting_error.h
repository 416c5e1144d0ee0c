#pragma once

#include <covariant/util/input_error.h>

#include <string>

namespace covariant {

// A RenderSettings member out of range. `setting()` is the member's name ("spp", "height"), so
// that a command can report it under its own option name; what() reads "RenderSettings::spp:
// ...".
class SettingError : public InputError {
 public:
  SettingError(std::string setting, const std::string& message)
      : InputError("RenderSettings::" + setting, message), setting_(std::move(setting)) {}
  const std::string& setting() const { return setting_; }

 private:
  std::string setting_;
};

}  // namespace covariant
