#pragma once

// Blender's Cycles run by the `cycles` section: the script it is given, one Blender process per
// run, and the times Cycles writes into its images.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace covariant {

// One Blender process: the file imported by Blender's glTF importer, with the instances of
// `records` added by geometry nodes when it is not empty (writeAnisotropicGridRecords), rendered
// once per entry of `bounces` (every Cycles bounce limit set to it; 0: direct light only).
struct CyclesJob {
  std::string blender;
  std::filesystem::path folder, script, gltf, records;
  int spp = 1, size = 1, threads = 0;
  std::vector<int> bounces;
};

struct CyclesRun {
  std::vector<double> renderSeconds;  // per entry of CyclesJob::bounces; empty when it failed
  double syncSeconds = -1.0;          // the first render's
  std::uint64_t peakRssBytes = 0;     // Blender's, from wait4
};

// Writes the script a job runs (blender/cycles_import.py and the render script) as job.script.
void writeCyclesScript(const CyclesJob& job);

CyclesRun runCycles(const CyclesJob& job);

// Blender on the PATH and its version line ("Blender 3.4.1"), or empty.
std::string blenderVersion(const std::string& blender);

// The last line of Blender's output that is not blank, for a failure's reason.
std::string lastBlenderLogLine(const CyclesJob& job);

}  // namespace covariant
