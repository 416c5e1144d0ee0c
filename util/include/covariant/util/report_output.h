#pragma once

// Where a JSON report goes: a file written atomically, or stdout for "-". With the report on
// stdout, the command's own lines go to stderr, so that stdout holds the JSON alone.

#include <cstdio>
#include <string>

namespace covariant {

bool reportToStdout(const std::string& path);

// Where the command prints its tables and summary: stderr when the report takes stdout.
std::FILE* textStream(const std::string& reportPath);

// Before the work: throws InputError unless the report can be written (nothing to check for
// none, "" or "-").
void checkReportTarget(const std::string& path);

// After the work: writes `json` to the file, or to stdout for "-"; nothing for "".
void writeReport(const std::string& path, const std::string& json);

}  // namespace covariant
