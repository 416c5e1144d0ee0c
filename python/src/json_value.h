#pragma once

// Python values and JSON text: scene entries given as dicts go to the scene loader's own parsers
// as JSON, and the library's JSON reports come back as dicts.

#include <pybind11/pybind11.h>

#include <string>

namespace covariant::python {

// `value` (dicts with string keys, lists, tuples, numpy arrays, str, bool, int, float, None) as
// JSON text. Throws InputError at `pointer` plus the path inside `value` for what JSON cannot hold
// (a non-finite number, a key that is no string, an object of another type).
std::string jsonText(const pybind11::handle& value, const std::string& pointer);

// `key` as a JSON pointer token (RFC 6901: "~" as "~0", "/" as "~1").
std::string pointerToken(std::string key);

// json.loads(text).
pybind11::object fromJson(const std::string& text);

}  // namespace covariant::python
