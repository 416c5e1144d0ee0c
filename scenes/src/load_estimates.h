#pragma once

// What loading a scene will allocate, estimated before it does, against LoadLimits::maxBytes.

#include <cstdint>
#include <string>

#include "mesh_spec.h"

namespace covariant {

// Upper bound of nlohmann's document for `text`.
std::uint64_t estimateDocumentBytes(const std::string& text);

// What building the mesh allocates.
std::uint64_t estimateMeshBytes(const MeshSpec& spec);

// The memory loading has committed to so far, by estimate.
class LoadBudget {
 public:
  LoadBudget(const std::string& file, std::uint64_t maxBytes, std::uint64_t committedBytes)
      : file_(file), maxBytes_(maxBytes), committed_(committedBytes) {}

  // ResourceError at FILE: POINTER when `bytes` more would exceed the budget; `what` names them.
  void commit(std::uint64_t bytes, const std::string& pointer, const std::string& what);

 private:
  const std::string& file_;
  std::uint64_t maxBytes_;
  std::uint64_t committed_;
};

}  // namespace covariant
