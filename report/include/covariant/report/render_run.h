#pragma once

#include <covariant/renderer/image_output.h>
#include <covariant/renderer/render_settings.h>
#include <covariant/renderer/shading_registry.h>

#include <covariant/cluster/cluster.h>

#include <functional>
#include <string>

namespace covariant {

struct RenderRunOptions {
  std::string scene;
  int gltfScene = -1;       // a glTF file's scene; -1: its default
  std::string output;       // the image; its extension picks the format
  std::string stats;        // empty: no statistics; "-": JSON on stdout
  bool quiet = false;       // no summary line, no legends of the AOV pictures
  RenderSettings settings;  // checked by the caller; its cancel flag and progress are polled
  DisplayMapping mapping;
  // Called once the render is done, before anything is written (a progress bar closes here).
  std::function<void()> rendered;
};

// `covariant render` in `cluster` (a cluster of one outside mpirun): loads the scene, checks every
// output target (rank 0 only), renders `variant` with the tiles exchanged across the cluster and,
// on rank 0, writes the image (an 8-bit one with AOVs gets one false-colour picture per AOV beside
// it), the statistics and the summary line. Once settings.cancel is raised, RenderCancelled is
// thrown and nothing is written; user errors are InputError.
void runRenderCommand(const RenderRunOptions& options, const ShadingVariantInfo& variant,
                      Cluster& cluster);

}  // namespace covariant
