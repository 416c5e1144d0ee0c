#include <covariant/renderer/hit_records.h>

#include "light_loop.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace covariant {

namespace {

std::size_t pixelsOf(int width, int height) {
  return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
}

bool sameHit(const SampleHit& a, const SampleHit& b) {
  return a.instance == b.instance && a.primitive == b.primitive && a.grazing == b.grazing;
}

void setBit(std::uint64_t* words, std::size_t bit) {
  words[bit / 64] |= std::uint64_t(1) << (bit % 64);
}

// The bits after the scene's lights: each of the point's two emitter samples that reached it on
// the side its unit world shading normal n faces, the test the variants make before shading it,
// away from grazing at both ends: a point of a flat emitter samples its own plane (cosines 0 up
// to rounding) and a small curved one is sampled up to its silhouette, where rounding decides,
// and such samples bring next to nothing (both cosines are factors of their light).
void recordEmitterSamples(const ShadingContext& context, const SurfacePoint& point,
                          const Normal3f& n, LightVisibility& visibility, std::uint64_t* lit) {
  const EmitterSamples& samples = visibility.emitterSamples();
  const std::size_t first = context.lights.size();
  for (std::size_t t = 0; t < kEmitterSampleBits; ++t) {
    const EmitterSample& sample = t == 0 ? samples.light : samples.brdf;
    if (!sample.present) continue;
    glm::vec3 l;
    float lightPdf;
    worldEmitterDirection(sample, point.pWorld, l, lightPdf);
    const bool grazing =
        !sample.atInfinity && std::abs(glm::dot(sample.normal, l)) < kGrazingCosine;
    if (dot(n, l) > kGrazingCosine && !grazing) setBit(lit, first + t);
  }
}

}  // namespace

std::size_t litWordsFor(std::size_t lightCount) {
  return (lightCount + kEmitterSampleBits + 63) / 64;
}

HitRecords::HitRecords(int width, int height, int spp, std::size_t lightCount)
    : width_(width),
      height_(height),
      spp_(spp),
      words_(litWordsFor(lightCount)),
      first_(pixelsOf(width, height)),
      firstLit_(first_.size() * words_, 0),
      uniform_(first_.size(), 1),
      samples_(first_.size()),
      samplesLit_(first_.size()) {}

void HitRecords::setPixel(int i, int j, const SampleHit* hits, const std::uint64_t* lit) {
  const std::size_t p = static_cast<std::size_t>(j) * width_ + i;
  const auto spp = static_cast<std::size_t>(spp_);
  first_[p] = hits[0];
  std::copy_n(lit, words_, firstLit_.data() + p * words_);
  bool uniform = true;
  for (std::size_t s = 1; s < spp && uniform; ++s)
    uniform = sameHit(hits[s], hits[0]) && std::equal(lit, lit + words_, lit + s * words_);
  uniform_[p] = uniform;
  samples_[p].clear();
  samplesLit_[p].clear();
  if (uniform) return;
  samples_[p].assign(hits, hits + spp);
  samplesLit_[p].assign(lit, lit + spp * words_);
}

const SampleHit* HitRecords::hitsOf(std::size_t pixel) const {
  return uniform_[pixel] ? &first_[pixel] : samples_[pixel].data();
}

const std::uint64_t* HitRecords::litOf(std::size_t pixel) const {
  return uniform_[pixel] ? firstLit_.data() + pixel * words_ : samplesLit_[pixel].data();
}

const SampleHit& HitRecords::hit(int i, int j, int sample) const {
  const std::size_t p = static_cast<std::size_t>(j) * width_ + i;
  return hitsOf(p)[uniform_[p] ? 0 : sample];
}

bool HitRecords::lit(int i, int j, int sample, std::size_t light) const {
  const std::size_t p = static_cast<std::size_t>(j) * width_ + i;
  const std::uint64_t* words = litOf(p) + (uniform_[p] ? 0 : sample) * words_;
  return (words[light / 64] >> (light % 64)) & 1u;
}

bool HitRecords::agree(const HitRecords& other, std::size_t pixel) const {
  const bool bothUniform = uniform_[pixel] && other.uniform_[pixel];
  const std::size_t samples = bothUniform ? 1 : static_cast<std::size_t>(spp_);
  const SampleHit *a = hitsOf(pixel), *b = other.hitsOf(pixel);
  const std::uint64_t *litA = litOf(pixel), *litB = other.litOf(pixel);
  for (std::size_t s = 0; s < samples; ++s) {
    const std::size_t sa = uniform_[pixel] ? 0 : s, sb = other.uniform_[pixel] ? 0 : s;
    if (a[sa].grazing || b[sb].grazing || a[sa].instance != b[sb].instance ||
        a[sa].primitive != b[sb].primitive ||
        !std::equal(litA + sa * words_, litA + (sa + 1) * words_, litB + sb * words_))
      return false;
  }
  return true;
}

// Per sample: instance, primitive (4 bytes each), grazing (1), the light words (8 each).
std::size_t HitRecords::rectBytes(int x0, int y0, int x1, int y1) const {
  return static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0) *
         static_cast<std::size_t>(spp_) * (9 + 8 * words_);
}

std::string HitRecords::packRect(int x0, int y0, int x1, int y1) const {
  std::string out;
  out.reserve(rectBytes(x0, y0, x1, y1));
  for (int j = y0; j < y1; ++j)
    for (int i = x0; i < x1; ++i)
      for (int s = 0; s < spp_; ++s) {
        const SampleHit& h = hit(i, j, s);
        out.append(reinterpret_cast<const char*>(&h.instance), 4);
        out.append(reinterpret_cast<const char*>(&h.primitive), 4);
        out.push_back(h.grazing ? 1 : 0);
        const std::size_t p = static_cast<std::size_t>(j) * width_ + i;
        const std::uint64_t* words = litOf(p) + (uniform_[p] ? 0 : s) * words_;
        out.append(reinterpret_cast<const char*>(words), 8 * words_);
      }
  return out;
}

bool HitRecords::unpackRect(int x0, int y0, int x1, int y1, const char* bytes, std::size_t size) {
  if (size != rectBytes(x0, y0, x1, y1)) return false;
  const auto spp = static_cast<std::size_t>(spp_);
  std::vector<SampleHit> hits(spp);
  std::vector<std::uint64_t> lit(spp * words_);
  for (int j = y0; j < y1; ++j)
    for (int i = x0; i < x1; ++i) {
      for (std::size_t s = 0; s < spp; ++s) {
        std::memcpy(&hits[s].instance, bytes, 4);
        std::memcpy(&hits[s].primitive, bytes + 4, 4);
        hits[s].grazing = bytes[8] != 0;
        std::memcpy(lit.data() + s * words_, bytes + 9, 8 * words_);
        bytes += 9 + 8 * words_;
      }
      setPixel(i, j, hits.data(), lit.data());
    }
  return true;
}

std::uint64_t estimateHitRecordBytes(int width, int height, std::size_t lightCount) {
  const std::uint64_t perPixel = sizeof(SampleHit) + 8 * litWordsFor(lightCount) + 1 +
                                 sizeof(std::vector<SampleHit>) +
                                 sizeof(std::vector<std::uint64_t>);
  return pixelsOf(width, height) * perPixel;
}

SampleHit recordSample(const ShadingContext& context, const SurfacePoint& point,
                       LightVisibility& visibility, std::uint64_t* lit) {
  const InstanceTransforms& m = (*context.transforms)[point.instance];
  const Normal3f n = normalWorldFromObject(m, point.nObject);
  std::fill_n(lit, litWordsFor(context.lights.size()), 0);
  for (std::size_t k = 0; k < context.lights.size(); ++k) {
    const PreparedLight& light = context.lights[k];
    if (light.type == LightType::kAmbient) continue;
    glm::vec3 l = visibility.environment().toLight;  // the environment: this sample's
    float falloff;
    if (light.type != LightType::kEnvironment) worldLightDirection(light, point.pWorld, l, falloff);
    if (dot(n, l) > 0.f && visibility.visible(k)) setBit(lit, k);
  }
  if (context.sampledLights) recordEmitterSamples(context, point, n, visibility, lit);
  const Normal3f ng = normalWorldFromObject(m, point.ngObject);
  const float incidence = std::abs(dot(ng, glm::normalize(context.eye - point.pWorld)));
  return {point.instance, point.primitive, incidence < kGrazingCosine};
}

std::vector<std::uint8_t> geometricTies(const HitRecords& a, const HitRecords& b) {
  if (a.width() != b.width() || a.height() != b.height() || a.spp() != b.spp() ||
      a.litWords() != b.litWords())
    throw std::invalid_argument("geometricTies: hit records of different shapes");
  std::vector<std::uint8_t> ties(pixelsOf(a.width(), a.height()), 0);
  for (std::size_t p = 0; p < ties.size(); ++p) ties[p] = !a.agree(b, p);
  return ties;
}

}  // namespace covariant
