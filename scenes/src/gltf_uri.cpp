#include "gltf_uri.h"

#include <covariant/util/file_source.h>

#include <cctype>
#include <system_error>

namespace covariant {

namespace {

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::optional<std::string> decodeUriPath(const std::string& uri) {
  std::string out;
  out.reserve(uri.size());
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%') {
      if (i + 2 >= uri.size()) return std::nullopt;
      const int hi = hexValue(uri[i + 1]), lo = hexValue(uri[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

std::string relativeUriProblem(const std::string& decoded) {
  if (decoded.empty()) return "the URI is empty";
  if (decoded.find('\0') != std::string::npos) return "the URI contains a NUL character";
  if (decoded.front() == '/' || decoded.front() == '\\' || decoded.front() == '~')
    return "absolute paths are not allowed; give a path relative to the model's folder";
  // A scheme ("http:", "file:", "C:") means the URI is not a relative path.
  std::size_t i = 0;
  while (i < decoded.size() && (std::isalnum(static_cast<unsigned char>(decoded[i])) ||
                                decoded[i] == '+' || decoded[i] == '-' || decoded[i] == '.'))
    ++i;
  if (i > 0 && i < decoded.size() && decoded[i] == ':' &&
      std::isalpha(static_cast<unsigned char>(decoded[0])))
    return "only relative file paths are supported, not \"" + decoded.substr(0, i + 1) + "\" URIs";
  for (const auto& part : std::filesystem::path(decoded))
    if (part == "..") return "\"..\" is not allowed: the URI would escape the model's folder";
  return {};
}

std::optional<std::filesystem::path> resolveInside(const std::filesystem::path& folder,
                                                   const std::filesystem::path& path) {
  const std::optional<std::string> canonical = fileSource().canonical(path.string());
  if (!canonical) return std::nullopt;
  const std::filesystem::path resolved = *canonical;
  const std::filesystem::path relative = resolved.lexically_relative(folder);
  if (relative.empty() || relative == ".") return std::nullopt;
  if (*relative.begin() == "..") return std::nullopt;
  return resolved;
}

}  // namespace covariant
