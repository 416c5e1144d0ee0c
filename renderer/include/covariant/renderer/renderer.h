#pragma once

#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/hit_records.h>
#include <covariant/renderer/image.h>
#include <covariant/renderer/render_settings.h>
#include <covariant/renderer/render_stats.h>
#include <covariant/renderer/shading_variant.h>
#include <covariant/scenes/scene.h>
#include <memory>
#include <vector>

namespace covariant {

struct TracePaths;  // path_forks.h

// Renders a Scene with Embree instances. One trace serves several shading variants: each image
// of render() comes from the same rays, samples and shadow tests; variants that trace the
// flattened (baked) scene get their own trace over the same samples.
class Renderer {
 public:
  // Keeps a reference: `scene` must outlive the renderer.
  Renderer(const Scene& scene, RenderSettings settings);
  // Takes the scene over, e.g. straight from loadAnyScene(path): the renderer keeps it.
  Renderer(Scene&& scene, RenderSettings settings);
  // A const temporary can be neither kept by reference nor moved from.
  Renderer(const Scene&& scene, RenderSettings settings) = delete;
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // With `records`, each trace made also records every sample's hit (hit_records.h); under a
  // TileSchedule the records travel with the tiles (TilePass::records).
  std::vector<Image> render(const std::vector<const ShadingVariantInfo*>& variants,
                            TraceHitRecords* records = nullptr);
  Image render(const ShadingVariantInfo& variant) { return std::move(render({&variant}).front()); }

  const RenderStats& stats() const { return stats_; }
  const Scene& scene() const { return scene_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Traced;  // an Embree scene with its Scene and per-instance transforms
  Traced& traced(bool flattened);
  // `paths`: null, or the trace's share of the comparison of paths (TraceHitRecords::paths).
  void trace(Traced& traced, const std::vector<const ShadingVariantInfo*>& variants,
             std::vector<Image*>& images, HitRecords* records, const TracePaths* paths,
             double progressBase, double progressShare);

  void prepare();  // what both constructors do once the scene is in place

  std::unique_ptr<const Scene> owned_;  // set when constructed from a temporary
  const Scene& scene_;
  RenderSettings settings_;
  int width_ = 0, height_ = 0;
  std::unique_ptr<EmbreeDevice> device_;
  std::unique_ptr<Traced> instanced_, flattened_;
  // The scene's environment light (its importance distribution), built by the first trace and
  // shared by the others: the instanced and the flattened scene have the same lights.
  std::shared_ptr<const EnvironmentLight> environment_;
  RenderStats stats_;
};

}  // namespace covariant
