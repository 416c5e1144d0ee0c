#pragma once

// A meaning error at a JSON pointer of a scene file. It reads "FILE: /pointer: message" as
// thrown; loadSceneFromString, which alone holds the text, turns it into
// "FILE:LINE:COL: /pointer: message".

#include <covariant/util/input_error.h>

#include <string>

#include "json_document.h"

namespace covariant {

class PointerError : public InputError {
 public:
  PointerError(const std::string& file, std::string pointer, const std::string& message)
      : InputError(locationOf(file, pointer), message),
        file_(file),
        pointer_(std::move(pointer)),
        message_(message) {}
  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::string pointer_;
  std::string message_;
};

}  // namespace covariant
