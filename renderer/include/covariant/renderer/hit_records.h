#pragma once

// What each sample of a trace hit, recorded exactly by the Renderer (no encoding, no averaging),
// so that two traces of the same samples can be compared sample by sample: which instance,
// which triangle, which lights lit it. validate decides geometric ties from these records.

#include <covariant/renderer/instance_transforms.h>
#include <covariant/renderer/shading_variant.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace covariant {

// Below this |cos| between the geometric normal and the view ray a hit counts as grazing. A
// float-rounding change of the triangle moves a hit along the surface by the change over the
// cosine: at 0.05 (within 2.9 degrees of grazing) that is a 20-fold amplification, and on the
// scenes in scenes/ every flattened-vs-instanced difference above 2e-5 came from hits below it.
inline constexpr float kGrazingCosine = 0.05f;
// A path's vertex this close to its triangle's edge (in barycentric coordinates) is a tie too: a
// direction rounded another way in another space may find the neighbouring triangle.
inline constexpr float kEdgeBarycentric = 1e-4f;

// One sample's hit. A miss is instance kMissed.
struct SampleHit {
  static constexpr std::uint32_t kMissed = 0xFFFFFFFFu;
  std::uint32_t instance = kMissed;  // leaf instance index (baking keeps the instance order)
  std::uint32_t primitive = 0;       // triangle index in the prototype (baking keeps the order)
  bool grazing = false;              // |cos(Ng, view)| < kGrazingCosine
};

// The light set's bits after the scene's lights (bit `lights` and `lights` + 1): the sampled
// lights' two samples of the point (EmitterSample: the light technique's point of an area light,
// the BRDF technique's direction to an area light or the environment).
inline constexpr std::size_t kEmitterSampleBits = 2;

// Every sample of one trace: its hit and the set of lights that lit it, one bit per light of
// the scene and kEmitterSampleBits more in litWords() 64-bit words. A light lit the sample when
// the surface faces it (world shading normal, the test every variant makes before asking for a
// shadow ray) and its shadow ray reaches the point (the environment: towards this sample's
// direction); an emitter sample when it reached the point unoccluded, the surface faces it and
// neither end sees the other within kGrazingCosine of its plane (where rounding decides, for next
// to no light); ambient lights are never in the set. Exact but compact: a pixel whose samples
// all saw the same (most of them) keeps one record, any other pixel one per sample, so that the
// memory grows with the pixels on edges, not with the samples of every pixel.
class HitRecords {
 public:
  HitRecords() = default;
  HitRecords(int width, int height, int spp, std::size_t lightCount);

  bool empty() const { return first_.empty(); }
  int width() const { return width_; }
  int height() const { return height_; }
  int spp() const { return spp_; }
  std::size_t litWords() const { return words_; }

  // The records of pixel (i, j), spp of them in sample order: hits[s] and its light set in
  // lit[s * litWords() ...]. Pixels are independent: threads may fill their own.
  void setPixel(int i, int j, const SampleHit* hits, const std::uint64_t* lit);

  const SampleHit& hit(int i, int j, int sample) const;
  bool lit(int i, int j, int sample, std::size_t light) const;

  // Every sample of the pixels of [x0, x1) x [y0, y1), row by row, as bytes (a distributed run
  // sends a tile's records with its pixels), and back: false if `bytes` is not such a rectangle.
  std::string packRect(int x0, int y0, int x1, int y1) const;
  bool unpackRect(int x0, int y0, int x1, int y1, const char* bytes, std::size_t size);
  std::size_t rectBytes(int x0, int y0, int x1, int y1) const;

  // True when pixel `pixel` (j * width + i) saw the same instance, triangle and lights at every
  // sample in both records, and no sample grazed in either.
  bool agree(const HitRecords& other, std::size_t pixel) const;

 private:
  const SampleHit* hitsOf(std::size_t pixel) const;
  const std::uint64_t* litOf(std::size_t pixel) const;

  int width_ = 0, height_ = 0, spp_ = 0;
  std::size_t words_ = 0;
  std::vector<SampleHit> first_;                 // per pixel: sample 0
  std::vector<std::uint64_t> firstLit_;          // per pixel: the lights of sample 0
  std::vector<std::uint8_t> uniform_;            // per pixel: every sample as sample 0
  std::vector<std::vector<SampleHit>> samples_;  // per pixel that is not uniform: every sample
  std::vector<std::vector<std::uint64_t>> samplesLit_;
};

// The 64-bit words of a light set of `lightCount` lights and the emitter samples.
std::size_t litWordsFor(std::size_t lightCount);

// Bytes HitRecords(width, height, spp, lightCount) allocates up front (pixels that are not
// uniform add their samples).
std::uint64_t estimateHitRecordBytes(int width, int height, std::size_t lightCount);

// The record of one shaded sample: `point` of the trace whose context is `context`, its lights
// and emitter samples asked of `visibility` (the shadow rays and samples the variants shared, so
// usually nothing is traced) and written to the litWordsFor(lights) words at `lit`.
SampleHit recordSample(const ShadingContext& context, const SurfacePoint& point,
                       LightVisibility& visibility, std::uint64_t* lit);

// The pixels (1) two traces of the same samples cannot be expected to agree on: some sample hit
// another instance or triangle, or was lit by another set of lights, or hit at a grazing angle in
// either trace. These are ties decided by float rounding of the geometry, not shading results.
std::vector<std::uint8_t> geometricTies(const HitRecords& a, const HitRecords& b);

// Of the camera samples of one variant, those whose path first leaves the reference's at one
// bounce (0: the camera's hit, which only a variant tracing other geometry can see differ):
// another instance or triangle there, or one path ended and the other did not; and of them the
// ties, where some decision of a sample up to that bounce came within the tie margin
// (BounceSample::margin) or a vertex was found at a grazing angle or at a triangle's edge.
struct BounceForks {
  std::uint64_t forks = 0;
  std::uint64_t ties = 0;
};

// `validate --integrator path`: each variant's path from every camera sample compared with the
// reference's, bounce by bounce. Set `reference` (and `tieMargin`) to have Renderer::render
// fill the rest; the reference must trace the instanced scene (it is traced first).
struct PathForks {
  const ShadingVariantInfo* reference = nullptr;  // null: paths are not compared
  double tieMargin = 0.0;
  // The reference turned by a rounding (validation.h, VariantRenders::perturbed): a variant's
  // fork at a bounce where one of their paths had already left the reference's is sensitive.
  std::vector<const ShadingVariantInfo*> perturbed;
  // Per variant of the render (its order), per bounce 0..maxBounces.
  std::vector<std::vector<BounceForks>> bounces;
  // Per variant, per pixel (j * width + i): kTiedPaths where some sample's path forked at a tie
  // and none forked otherwise, so that the pixel's difference comes from tied paths alone;
  // kSensitivePaths where some forked where a perturbed reference's path had left the
  // reference's already (and none forked otherwise); else kComparedPixel.
  std::vector<std::vector<std::uint8_t>> tiedPixels;
  static constexpr std::uint8_t kComparedPixel = 0, kTiedPaths = 1, kSensitivePaths = 3;
};

// The records of the traces of one Renderer::render call; a trace not made stays empty.
struct TraceHitRecords {
  HitRecords instanced, flattened;
  HitRecords& of(bool flattenedTrace) { return flattenedTrace ? flattened : instanced; }
  PathForks paths;
};

}  // namespace covariant
