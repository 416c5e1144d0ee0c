#pragma once

// The path policy for files a glTF model references: relative URIs only, resolved inside the
// model's own folder. Used both before tinygltf runs (for messages that name the buffer) and
// inside the file-system callbacks tinygltf calls (so that nothing else can be opened).

#include <filesystem>
#include <optional>
#include <string>

namespace covariant {

// Percent-decodes a URI exactly as tinygltf does before opening a file ('+' becomes a space),
// so that the checks see the path tinygltf will open. nullopt for a malformed escape.
std::optional<std::string> decodeUriPath(const std::string& uri);

// Why a decoded URI may not be opened (empty, NUL, absolute, a scheme such as http:, or a ".."
// component), or an empty string if it may.
std::string relativeUriProblem(const std::string& decoded);

// `path` with symlinks resolved (weakly_canonical) if it lies strictly inside `folder`, which
// must itself be canonical; nullopt otherwise.
std::optional<std::filesystem::path> resolveInside(const std::filesystem::path& folder,
                                                   const std::filesystem::path& path);

}  // namespace covariant
