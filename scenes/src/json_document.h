#pragma once

// The JSON document under both loaders (scene files and glTF): strict syntax, no duplicate keys
// (nlohmann would keep the last silently), errors located FILE:LINE:COL for syntax and
// FILE: /json/pointer for a duplicate key.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace covariant {

// The document of `text`, as nlohmann::json or (keeping objects in file order)
// nlohmann::ordered_json. Iterative, so nesting depth is bounded by memory only. InputError names
// `file`; `context` starts the message ("in the GLB's JSON chunk: ").
template <class Json>
Json parseJsonDocument(const std::string& text, const std::string& file,
                       const std::string& context = "");

// A member of the root object whose array is streamed: each element is handed to `sink` with
// its index as soon as it is complete and the document keeps null in its place, so that a list
// of millions is never held at once. Syntax and duplicate-key errors are reported exactly as
// without streaming; an exception from the sink ends the parse.
template <class Json>
struct StreamedArray {
  std::string key;
  std::function<void(Json& element, std::size_t index)> sink;
};

template <class Json>
Json parseJsonDocument(const std::string& text, const std::string& file,
                       const StreamedArray<Json>& streamed);

// One reference token of a JSON pointer: "~" as "~0", "/" as "~1".
std::string escapePointerToken(std::string_view token);

// The reference tokens of a JSON pointer, unescaped: "/a~1b/0" as {"a/b", "0"}.
std::vector<std::string> pointerTokens(const std::string& pointer);

// "FILE: /pointer", or either alone when the other is empty.
std::string locationOf(const std::string& file, const std::string& pointer);

}  // namespace covariant
