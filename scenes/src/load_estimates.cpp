#include "load_estimates.h"

#include <covariant/util/format_bytes.h>

#include <covariant/util/file_source.h>
#include <covariant/util/input_error.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <limits>
#include <sstream>
#include <system_error>

#include "json_document.h"

namespace covariant {

namespace {

std::uint64_t saturatingAdd(std::uint64_t a, std::uint64_t b) {
  return a > std::numeric_limits<std::uint64_t>::max() - b
             ? std::numeric_limits<std::uint64_t>::max()
             : a + b;
}

}  // namespace

namespace {

// What nlohmann's document of some text costs: a container a heap block and a slot, a member or
// element its slot with the vectors' growth slack, a string its own block.
struct DocumentTally {
  std::uint64_t containers = 0, members = 0, elements = 0, quotes = 0;

  void add(char c) {
    containers += c == '{' || c == '[';
    members += c == ':';
    elements += c == ',';
    quotes += c == '"';
  }
  std::uint64_t bytes() const {
    return 64 * containers + 96 * members + 32 * elements + 24 * quotes;
  }
};

// Walks the text as JSON's structure (strings skipped for nesting), to find the root object's
// "instances" list and tally its elements apart from the rest.
class StreamedListScan {
 public:
  std::uint64_t estimate(const std::string& text) {
    for (const char c : text) step(c);
    endElement();
    return text.size() + rest_.bytes() + largest_;
  }

 private:
  void step(char c) {
    const bool opensElement = depth_ == 2 && !inString_ && (c == '{' || c == '[');
    if (inList_ && (depth_ > 2 || opensElement)) {  // an element of the list
      current_.add(c);
      ++currentLength_;
    } else {
      rest_.add(c);  // the list's own commas stay: each streamed element leaves a null behind
    }
    if (inString_) return stringStep(c);
    if (c == '"') {
      inString_ = true;
      token_.clear();
    } else if (c == '{' || c == '[') {
      openContainer(c);
    } else if (c == '}' || c == ']') {
      closeContainer();
    } else if (c == ',' && inList_ && depth_ == 2) {
      endElement();
    } else if (c == ':' && depth_ == 1) {
      afterKey_ = token_ == "instances";
    } else if (c != ' ' && c != '\t' && c != '\n' && c != '\r') {
      afterKey_ = false;  // a scalar value
    }
  }

  void stringStep(char c) {
    if (escaped_) {
      escaped_ = false;
    } else if (c == '\\') {
      escaped_ = true;
    } else if (c == '"') {
      inString_ = false;
    } else if (token_.size() < 16) {
      token_ += c;
    }
  }

  void openContainer(char c) {
    ++depth_;
    if (depth_ == 2 && afterKey_ && c == '[') inList_ = true;
    afterKey_ = false;
  }

  void closeContainer() {
    if (inList_ && depth_ == 2) {
      endElement();
      inList_ = false;
    }
    if (depth_ > 0) --depth_;
  }

  // The element just read: held alone while it is flattened.
  void endElement() {
    largest_ = std::max(largest_, current_.bytes() + currentLength_);
    current_ = DocumentTally();
    currentLength_ = 0;
  }

  DocumentTally rest_, current_;
  std::uint64_t currentLength_ = 0, largest_ = 0;
  std::size_t depth_ = 0;
  bool inString_ = false, escaped_ = false, afterKey_ = false, inList_ = false;
  std::string token_;
};

}  // namespace

// The text, the document of everything but the root's "instances" list, and the largest element
// of that list: the list is streamed, each element built, flattened and dropped in turn.
std::uint64_t estimateDocumentBytes(const std::string& text) {
  return StreamedListScan().estimate(text);
}

// Positions, normals and texture coordinates (32 bytes a vertex), indices (12 a triangle),
// doubled for the vectors' growth; an OBJ file about ten times its size (the text, tinyobjloader's
// copy and attributes, the mesh).
std::uint64_t estimateMeshBytes(const MeshSpec& spec) {
  auto grid = [](std::uint64_t across, std::uint64_t down) {
    return 2 * ((across + 1) * (down + 1) * 32 + 2 * across * down * 12);
  };
  switch (spec.source) {
    case MeshSource::kSphere:
      return grid(std::uint64_t(spec.around), std::uint64_t(spec.down));
    case MeshSource::kBezierPatch:
      return grid(std::uint64_t(spec.resolution), std::uint64_t(spec.resolution));
    case MeshSource::kFile:
      return fileSource().status(spec.file).size.value_or(0) * 10;
    default:
      return 4096;  // cube, plane, analytic sphere; glTF imports have their own GltfLimits
  }
}

void LoadBudget::commit(std::uint64_t bytes, const std::string& pointer, const std::string& what) {
  committed_ = saturatingAdd(committed_, bytes);
  if (committed_ > maxBytes_)
    throw ResourceError(locationOf(file_, pointer) + ": " + what + " needs about " +
                        formatBytes(committed_) + " in all, more than the " +
                        formatBytes(maxBytes_) + " available");
}

}  // namespace covariant
