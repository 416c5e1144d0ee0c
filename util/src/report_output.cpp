#include <covariant/util/report_output.h>

#include <covariant/util/output_file.h>

namespace covariant {

bool reportToStdout(const std::string& path) {
  return path == "-";
}

std::FILE* textStream(const std::string& reportPath) {
  return reportToStdout(reportPath) ? stderr : stdout;
}

void checkReportTarget(const std::string& path) {
  if (!path.empty() && !reportToStdout(path)) checkWritableTarget(path, true);
}

void writeReport(const std::string& path, const std::string& json) {
  if (path.empty()) return;
  if (!reportToStdout(path)) {
    writeFileAtomically(path, json);
    return;
  }
  std::fputs(json.c_str(), stdout);
  std::fflush(stdout);
}

}  // namespace covariant
