#include <covariant/renderer/embree_scene.h>

#include <covariant/geometry/input_error.h>
#include <covariant/scenes/scene.h>

#include <embree3/rtcore.h>
#include <chrono>
#include <mutex>
#include <new>
#include <string>
#include <vector>

namespace covariant {

namespace {

const char* errorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "none";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "error";
}

// Small RAII owners for Embree handles.
struct SceneHandle {
  RTCScene scene = nullptr;
  explicit SceneHandle(RTCScene s) : scene(s) {}
  SceneHandle(SceneHandle&& o) noexcept : scene(o.scene) { o.scene = nullptr; }
  SceneHandle& operator=(SceneHandle&&) = delete;
  ~SceneHandle() {
    if (scene) rtcReleaseScene(scene);
  }
};

struct GeometryHandle {
  RTCGeometry geometry = nullptr;
  explicit GeometryHandle(RTCGeometry g) : geometry(g) {}
  ~GeometryHandle() {
    if (geometry) rtcReleaseGeometry(geometry);
  }
  GeometryHandle(const GeometryHandle&) = delete;
  GeometryHandle& operator=(const GeometryHandle&) = delete;
};

// An intersect context that carries the caller's filter; Embree hands it back to the callback.
struct FilterContext {
  RTCIntersectContext context;  // must stay first: Embree sees a pointer to it
  const HitFilter* filter;
};

}  // namespace

struct EmbreeDevice::Impl {
  RTCDevice device = nullptr;
  std::atomic<std::int64_t>* bytes = nullptr;  // EmbreeDevice::bytes_
  std::atomic<std::int64_t> limit{std::numeric_limits<std::int64_t>::max()};
  std::mutex mutex;
  RTCError firstError = RTC_ERROR_NONE;
  std::string message;
};

namespace {

// Embree calls this from inside the failing call; exceptions must not cross Embree's C frames,
// so the error is recorded here and thrown by throwIfError() right after the call returns.
void onEmbreeError(void* user, RTCError code, const char* text) {
  auto* impl = static_cast<EmbreeDevice::Impl*>(user);
  std::lock_guard<std::mutex> lock(impl->mutex);
  if (impl->firstError == RTC_ERROR_NONE) {
    impl->firstError = code;
    impl->message = text ? text : "";
  }
}

bool onEmbreeMemory(void* user, ssize_t bytes, bool /*post*/) {
  auto* impl = static_cast<EmbreeDevice::Impl*>(user);
  const auto delta = static_cast<std::int64_t>(bytes);
  const std::int64_t total = impl->bytes->fetch_add(delta) + delta;
  // Embree performs no allocation it was refused (and never asks for deallocations), so the
  // refused bytes are taken back here; it then cancels the build with RTC_ERROR_OUT_OF_MEMORY.
  if (delta > 0 && total > impl->limit.load()) {
    impl->bytes->fetch_sub(delta);
    return false;
  }
  return true;
}

}  // namespace

EmbreeDevice::EmbreeDevice(int threads)
    : EmbreeDevice(threads > 0 ? "threads=" + std::to_string(threads) : std::string()) {}

EmbreeDevice::EmbreeDevice(const std::string& config) : impl_(std::make_unique<Impl>()) {
  impl_->bytes = &bytes_;
  impl_->device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (!impl_->device) {
    // Embree 3 keeps no message for a device it failed to create, only the code.
    throw EmbreeError("Embree device creation failed" +
                      (config.empty() ? std::string() : " for config \"" + config + "\"") + ": " +
                      errorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(impl_->device, onEmbreeError, impl_.get());
  rtcSetDeviceMemoryMonitorFunction(impl_->device, onEmbreeMemory, impl_.get());
}

void EmbreeDevice::setMemoryLimit(std::int64_t bytes) {
  impl_->limit = bytes;
}

EmbreeDevice::~EmbreeDevice() {
  if (impl_ && impl_->device) rtcReleaseDevice(impl_->device);
}

void EmbreeDevice::throwIfError() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->firstError == RTC_ERROR_NONE) return;
  const RTCError code = impl_->firstError;
  const std::string text = "Embree " + std::string(errorName(code)) +
                           (impl_->message.empty() ? "" : ": " + impl_->message);
  impl_->firstError = RTC_ERROR_NONE;
  impl_->message.clear();
  if (code == RTC_ERROR_OUT_OF_MEMORY) throw ResourceError(text);
  throw EmbreeError(text);
}

struct EmbreeScene::Impl {
  EmbreeDevice* owner = nullptr;
  std::vector<SceneHandle> prototypes;  // index = Scene prototype
  RTCScene top = nullptr;
  std::vector<std::uint32_t> geometryToInstance;  // flattened mode: geomID -> instance

  ~Impl() {
    if (top) rtcReleaseScene(top);
  }
};

namespace {

constexpr RTCSceneFlags kSceneFlags = RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION;

RTCGeometry newTriangleGeometry(RTCDevice device, const TriangleMesh& mesh) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (!geometry) return nullptr;
  // Embree-owned buffers: it pads them as its SIMD loads need.
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.positions.size()));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.triangles.size()));
  if (vertices && indices) {
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
      for (int k = 0; k < 3; ++k) vertices[3 * i + k] = mesh.positions[i][k];
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) indices[3 * i + k] = mesh.triangles[i][k];
  }
  rtcCommitGeometry(geometry);
  return geometry;
}

RTCGeometry newUnitSphereGeometry(RTCDevice device) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  if (!geometry) return nullptr;
  auto* point = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
  if (point) {
    point[0] = point[1] = point[2] = 0.f;
    point[3] = 1.f;  // radius
  }
  rtcCommitGeometry(geometry);
  return geometry;
}

void setInstanceTransform(RTCGeometry geometry, const Affine& m) {
  float columns[12];  // FLOAT3X4_COLUMN_MAJOR: the columns of A, then t
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) columns[3 * c + r] = static_cast<float>(m.A[c][r]);
  for (int r = 0; r < 3; ++r) columns[9 + r] = static_cast<float>(m.t[r]);
  rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, columns);
}

void toEmbree(const Ray& ray, RTCRay& out) {
  out.org_x = ray.origin.x;
  out.org_y = ray.origin.y;
  out.org_z = ray.origin.z;
  out.dir_x = ray.direction.x;
  out.dir_y = ray.direction.y;
  out.dir_z = ray.direction.z;
  out.tnear = ray.tnear;
  out.tfar = ray.tfar;
  out.time = 0.f;
  out.mask = 0xFFFFFFFFu;
  out.id = 0;
  out.flags = 0;
}

Hit fromEmbree(const RTCRayHit& rayhit, const std::vector<std::uint32_t>& geometryToInstance) {
  Hit hit;
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.t = rayhit.ray.tfar;
  hit.instance = rayhit.hit.instID[0] != RTC_INVALID_GEOMETRY_ID
                     ? rayhit.hit.instID[0]
                     : geometryToInstance[rayhit.hit.geomID];
  hit.primitive = rayhit.hit.primID;
  hit.u = rayhit.hit.u;
  hit.v = rayhit.hit.v;
  hit.ngObject = {rayhit.hit.Ng_x, rayhit.hit.Ng_y, rayhit.hit.Ng_z};
  return hit;
}

void runFilter(const RTCFilterFunctionNArguments* args) {
  const auto* context = reinterpret_cast<const FilterContext*>(args->context);
  if (!context->filter) return;
  // Primary rays are traced one at a time, so N is 1 here; the loop keeps it right for packets.
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    Ray ray;
    ray.origin = {RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i),
                  RTCRayN_org_z(args->ray, args->N, i)};
    ray.direction = {RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                     RTCRayN_dir_z(args->ray, args->N, i)};
    Hit hit;
    hit.t = RTCRayN_tfar(args->ray, args->N, i);
    const unsigned inst = RTCHitN_instID(args->hit, args->N, i, 0);
    hit.instance = inst != RTC_INVALID_GEOMETRY_ID ? inst : RTCHitN_geomID(args->hit, args->N, i);
    hit.primitive = RTCHitN_primID(args->hit, args->N, i);
    hit.u = RTCHitN_u(args->hit, args->N, i);
    hit.v = RTCHitN_v(args->hit, args->N, i);
    hit.ngObject = {RTCHitN_Ng_x(args->hit, args->N, i), RTCHitN_Ng_y(args->hit, args->N, i),
                    RTCHitN_Ng_z(args->hit, args->N, i)};
    if (!(*context->filter)(ray, hit)) args->valid[i] = 0;
  }
}

}  // namespace

EmbreeScene::EmbreeScene(EmbreeDevice& device, const Scene& scene, Mode mode)
    : impl_(std::make_unique<Impl>()) {
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t bytesBefore = device.bytesInUse();
  RTCDevice dev = device.impl().device;
  impl_->owner = &device;
  auto check = [&] { device.throwIfError(); };

  // Prototypes first, committed before any instance refers to them.
  impl_->prototypes.reserve(scene.prototypes.size());
  std::vector<bool> used(scene.prototypes.size(), false);
  for (const Instance& instance : scene.instances) used[instance.prototype] = true;
  for (std::size_t p = 0; p < scene.prototypes.size(); ++p) {
    const Prototype& prototype = scene.prototypes[p];
    const bool instanced =
        mode == Mode::kInstanced || prototype.kind == PrototypeKind::kAnalyticSphere;
    if (!used[p] || !instanced) {
      impl_->prototypes.emplace_back(nullptr);
      continue;
    }
    impl_->prototypes.emplace_back(rtcNewScene(dev));
    check();
    RTCScene s = impl_->prototypes.back().scene;
    rtcSetSceneFlags(s, kSceneFlags);
    GeometryHandle geometry(prototype.kind == PrototypeKind::kAnalyticSphere
                                ? newUnitSphereGeometry(dev)
                                : newTriangleGeometry(dev, prototype.mesh));
    check();
    rtcAttachGeometryByID(s, geometry.geometry, 0);
    rtcCommitScene(s);
    check();
  }

  // Then the instances (or baked meshes), then the top-level scene.
  impl_->top = rtcNewScene(dev);
  check();
  rtcSetSceneFlags(impl_->top, kSceneFlags);
  rtcSetSceneBuildQuality(impl_->top, RTC_BUILD_QUALITY_MEDIUM);
  if (mode == Mode::kFlattened) impl_->geometryToInstance.resize(scene.instances.size());
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& instance = scene.instances[i];
    const Prototype& prototype = scene.prototypes[instance.prototype];
    const auto id = static_cast<unsigned>(i);
    if (impl_->prototypes[instance.prototype].scene) {
      GeometryHandle geometry(rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE));
      check();
      rtcSetGeometryInstancedScene(geometry.geometry, impl_->prototypes[instance.prototype].scene);
      setInstanceTransform(geometry.geometry, instance.worldFromObject);
      rtcCommitGeometry(geometry.geometry);
      rtcAttachGeometryByID(impl_->top, geometry.geometry, id);
    } else {
      GeometryHandle geometry(newTriangleGeometry(dev, prototype.mesh));
      check();
      rtcAttachGeometryByID(impl_->top, geometry.geometry, id);
      impl_->geometryToInstance[i] = id;
    }
    check();
  }
  rtcCommitScene(impl_->top);
  check();
  buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  embreeBytes_ = device.bytesInUse() - bytesBefore;
}

EmbreeScene::~EmbreeScene() = default;

Hit EmbreeScene::intersect(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit;
  toEmbree(ray, rayhit.ray);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->top, &context, &rayhit);
  return fromEmbree(rayhit, impl_->geometryToInstance);
}

Hit EmbreeScene::intersect(const Ray& ray, const HitFilter& filter) const {
  FilterContext context;
  rtcInitIntersectContext(&context.context);
  context.context.filter = runFilter;
  context.filter = &filter;
  RTCRayHit rayhit;
  toEmbree(ray, rayhit.ray);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->top, &context.context, &rayhit);
  return fromEmbree(rayhit, impl_->geometryToInstance);
}

void EmbreeScene::intersectPacket(const Ray* rays, Hit* hits, int count,
                                  const HitFilter* filter) const {
  static_assert(kPacketSize == 8, "the packet calls below are rtcIntersect8");
  FilterContext context;
  rtcInitIntersectContext(&context.context);
  context.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  if (filter && *filter) context.context.filter = runFilter;
  context.filter = filter;
  alignas(32) int valid[8];
  alignas(32) RTCRayHit8 packet;
  for (int k = 0; k < 8; ++k) {
    const bool active = k < count;
    valid[k] = active ? -1 : 0;
    const Ray& ray = rays[active ? k : 0];
    packet.ray.org_x[k] = ray.origin.x;
    packet.ray.org_y[k] = ray.origin.y;
    packet.ray.org_z[k] = ray.origin.z;
    packet.ray.dir_x[k] = ray.direction.x;
    packet.ray.dir_y[k] = ray.direction.y;
    packet.ray.dir_z[k] = ray.direction.z;
    packet.ray.tnear[k] = ray.tnear;
    packet.ray.tfar[k] = ray.tfar;
    packet.ray.time[k] = 0.f;
    packet.ray.mask[k] = 0xFFFFFFFFu;
    packet.ray.id[k] = static_cast<unsigned>(k);
    packet.ray.flags[k] = 0;
    packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect8(valid, impl_->top, &context.context, &packet);
  for (int k = 0; k < count; ++k) {
    Hit& hit = hits[k];
    hit = Hit();
    if (packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
    hit.t = packet.ray.tfar[k];
    const unsigned inst = packet.hit.instID[0][k];
    hit.instance =
        inst != RTC_INVALID_GEOMETRY_ID ? inst : impl_->geometryToInstance[packet.hit.geomID[k]];
    hit.primitive = packet.hit.primID[k];
    hit.u = packet.hit.u[k];
    hit.v = packet.hit.v[k];
    hit.ngObject = {packet.hit.Ng_x[k], packet.hit.Ng_y[k], packet.hit.Ng_z[k]};
  }
}

bool EmbreeScene::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay embreeRay;
  toEmbree(ray, embreeRay);
  rtcOccluded1(impl_->top, &context, &embreeRay);
  return embreeRay.tfar < 0.f;  // Embree sets tfar to -inf on a hit
}

float EmbreeScene::intersectDistance(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit;
  toEmbree(ray, rayhit.ray);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->top, &context, &rayhit);
  return rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<float>::infinity()
                                                      : rayhit.ray.tfar;
}

}  // namespace covariant
