#pragma once

// The only module of covariant that talks to Embree. Everything else sees Ray, Hit and these two
// classes, so moving to Embree 4 is a change to embree_scene.cpp alone.

#include <atomic>
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace covariant {

struct Scene;

// An Embree error reported through the device error callback; the command exits with 3.
class EmbreeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint32_t kNoHit = std::numeric_limits<std::uint32_t>::max();

struct Ray {
  glm::vec3 origin{0.f};
  glm::vec3 direction{0.f, 0.f, 1.f};
  float tnear = 0.f;
  float tfar = std::numeric_limits<float>::infinity();
};

// A hit as Embree reports it: in the object space of the instance that was hit.
struct Hit {
  float t = std::numeric_limits<float>::infinity();
  std::uint32_t instance = kNoHit;  // leaf instance index of the Scene
  std::uint32_t primitive = kNoHit;
  float u = 0.f, v = 0.f;   // barycentrics: p = (1-u-v) p0 + u p1 + v p2
  glm::vec3 ngObject{0.f};  // geometric normal, object space, not normalised, outward
  bool valid() const { return instance != kNoHit; }
};

// Decides during traversal whether a candidate hit counts (false: keep looking behind it).
using HitFilter = std::function<bool(const Ray& ray, const Hit& candidate)>;

class EmbreeDevice {
 public:
  // `threads` 0 lets Embree use every core; builds follow the TBB arena of the caller anyway.
  explicit EmbreeDevice(int threads = 0);
  // `config` goes to rtcNewDevice as written ("threads=2,verbose=1"); a device Embree refuses is
  // an EmbreeError naming the config.
  explicit EmbreeDevice(const std::string& config);
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  // Bytes Embree holds right now, from its memory monitor callback.
  std::int64_t bytesInUse() const { return bytes_.load(); }
  // Embree allocations that would take bytesInUse() beyond `bytes` are refused: the build in
  // progress fails with RTC_ERROR_OUT_OF_MEMORY, thrown by throwIfError as ResourceError.
  void setMemoryLimit(std::int64_t bytes);
  // Throws EmbreeError if an Embree call since the last check reported an error.
  void throwIfError();

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
  std::atomic<std::int64_t> bytes_{0};
};

class EmbreeScene {
 public:
  enum class Mode {
    kInstanced,  // one prototype per mesh, one Embree instance per Scene instance
    kFlattened,  // triangle meshes attached directly (their transforms must be identity)
  };

  EmbreeScene(EmbreeDevice& device, const Scene& scene, Mode mode = Mode::kInstanced);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  Hit intersect(const Ray& ray) const;
  Hit intersect(const Ray& ray, const HitFilter& filter) const;
  // Coherent rays (neighbouring primary rays) in one Embree packet of up to kPacketSize; the
  // filter, if any, applies to every ray. Same hits as intersect() one ray at a time.
  static constexpr int kPacketSize = 8;
  void intersectPacket(const Ray* rays, Hit* hits, int count,
                       const HitFilter* filter = nullptr) const;

  // True if anything lies in (tnear, tfar) along the ray.
  bool occluded(const Ray& ray) const;

  // Closest-hit distances only, rtcIntersect1 and nothing else: the bare loop of benchmarks.
  float intersectDistance(const Ray& ray) const;

  double buildSeconds() const { return buildSeconds_; }
  std::int64_t embreeBytes() const { return embreeBytes_; }  // held by this scene after build

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double buildSeconds_ = 0.0;
  std::int64_t embreeBytes_ = 0;
};

}  // namespace covariant
