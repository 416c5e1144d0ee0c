#pragma once

#include <string>

namespace covariant {

// The versions a report names, so that a result can be traced to the code that produced it:
// covariant's own (the CMake project version) and those of the Embree and OpenImageIO headers
// it was built with.
struct LibraryVersions {
  std::string covariant;
  std::string embree;
  std::string openImageIO;
};

LibraryVersions libraryVersions();

}  // namespace covariant
