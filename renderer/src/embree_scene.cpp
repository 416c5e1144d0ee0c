#include <covariant/renderer/embree_scene.h>

#include <covariant/renderer/instance_transforms.h>
#include <covariant/scenes/scene.h>
#include <covariant/util/input_error.h>

#include <embree3/rtcore.h>
#include <algorithm>
#include <chrono>
#include <string>

namespace covariant {

void releaseEmbreeHandle(RTCDeviceTy* handle) {
  rtcReleaseDevice(handle);
}
void releaseEmbreeHandle(RTCSceneTy* handle) {
  rtcReleaseScene(handle);
}
void releaseEmbreeHandle(RTCGeometryTy* handle) {
  rtcReleaseGeometry(handle);
}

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

}  // namespace

struct EmbreeCallbacks {
  // Embree calls this from inside the failing call; exceptions must not cross Embree's C frames,
  // so the error is recorded here and thrown by throwIfError() right after the call returns.
  static void onError(void* user, RTCError code, const char* text) {
    static_cast<EmbreeDevice*>(user)->recordError(code, text);
  }
  static bool onMemory(void* user, ssize_t bytes, bool /*post*/) {
    return static_cast<EmbreeDevice*>(user)->charge(static_cast<std::int64_t>(bytes));
  }
};

EmbreeDevice::EmbreeDevice(int threads)
    : EmbreeDevice(threads > 0 ? "threads=" + std::to_string(threads) : std::string()) {}

EmbreeDevice::EmbreeDevice(const std::string& config)
    : device_(rtcNewDevice(config.empty() ? nullptr : config.c_str())) {
  if (!device_) {
    // Embree 3 keeps no message for a device it failed to create, only the code.
    throw EmbreeError("Embree device creation failed" +
                      (config.empty() ? std::string() : " for config \"" + config + "\"") + ": " +
                      errorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(device_.get(), EmbreeCallbacks::onError, this);
  rtcSetDeviceMemoryMonitorFunction(device_.get(), EmbreeCallbacks::onMemory, this);
}

void EmbreeDevice::recordError(int code, const char* text) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (firstError_ != RTC_ERROR_NONE) return;
  firstError_ = code;
  message_ = text ? text : "";
}

// Embree performs no allocation it was refused (and never asks for deallocations), so refused
// bytes are taken back here; it then cancels the build with RTC_ERROR_OUT_OF_MEMORY.
bool EmbreeDevice::charge(std::int64_t delta) {
  const std::int64_t total = bytes_.fetch_add(delta) + delta;
  if (delta > 0 && total > limit_.load()) {
    bytes_.fetch_sub(delta);
    return false;
  }
  return true;
}

void EmbreeDevice::throwIfError() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (firstError_ == RTC_ERROR_NONE) return;
  const auto code = static_cast<RTCError>(firstError_);
  const std::string text =
      "Embree " + std::string(errorName(code)) + (message_.empty() ? "" : ": " + message_);
  firstError_ = RTC_ERROR_NONE;
  message_.clear();
  if (code == RTC_ERROR_OUT_OF_MEMORY) throw ResourceError(text);
  throw EmbreeError(text);
}

// One prototype's instances as one user geometry: primitive k is the instance members[k] (or
// first + k when the prototype's instances are contiguous in the scene), whose record moves the
// ray into object space before it continues in the prototype scene (Embree's user_geometry
// tutorial). Hits carry the instance index in instID[0], as native instances do. The build
// bounds each instance from the scene's matrices; the records exist only after it.
struct EmbreeScene::InstanceArray {
  RTCScene prototype = nullptr;
  const Instance* instances = nullptr;      // the scene's, read by the build
  const InstanceRecord* records = nullptr;  // read by traversal
  std::vector<std::uint32_t> members;       // empty: contiguous from `first`
  std::uint32_t first = 0;
  glm::vec3 centre{0.f}, halfExtent{0.f};  // the prototype's object-space box
  float radius = 0.f;                      // of the ball about `centre` that holds it

  std::uint32_t instance(unsigned primitive) const {
    return members.empty() ? first + primitive : members[primitive];
  }
};

namespace {

using InstanceArray = EmbreeScene::InstanceArray;

constexpr RTCSceneFlags kSceneFlags = RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION;

// The one place a Ray becomes Embree's: lane i of an N-wide ray (N = 1 is RTCRay).
void fillRay(const Ray& ray, RTCRayN* out, unsigned N, unsigned i) {
  RTCRayN_org_x(out, N, i) = ray.origin.x;
  RTCRayN_org_y(out, N, i) = ray.origin.y;
  RTCRayN_org_z(out, N, i) = ray.origin.z;
  RTCRayN_dir_x(out, N, i) = ray.direction.x;
  RTCRayN_dir_y(out, N, i) = ray.direction.y;
  RTCRayN_dir_z(out, N, i) = ray.direction.z;
  RTCRayN_tnear(out, N, i) = ray.tnear;
  RTCRayN_tfar(out, N, i) = ray.tfar;
  RTCRayN_time(out, N, i) = 0.f;
  RTCRayN_mask(out, N, i) = 0xFFFFFFFFu;
  RTCRayN_id(out, N, i) = i;
  RTCRayN_flags(out, N, i) = 0;
}

void clearHit(RTCHitN* hit, unsigned N, unsigned i) {
  RTCHitN_geomID(hit, N, i) = RTC_INVALID_GEOMETRY_ID;
  RTCHitN_instID(hit, N, i, 0) = RTC_INVALID_GEOMETRY_ID;
}

Ray rayOf(RTCRayN* ray, unsigned N, unsigned i) {
  Ray out;
  out.origin = {RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i)};
  out.direction = {RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i)};
  out.tnear = RTCRayN_tnear(ray, N, i);
  out.tfar = RTCRayN_tfar(ray, N, i);
  return out;
}

// The one conversion of an Embree hit: lane i of N. Outside an instance (flattened meshes) the
// geometry ID is the instance index.
Hit hitOf(RTCRayN* ray, RTCHitN* hit, unsigned N, unsigned i) {
  Hit out;
  const unsigned geometry = RTCHitN_geomID(hit, N, i);
  if (geometry == RTC_INVALID_GEOMETRY_ID) return out;
  const unsigned instance = RTCHitN_instID(hit, N, i, 0);
  out.t = RTCRayN_tfar(ray, N, i);
  out.instance = instance != RTC_INVALID_GEOMETRY_ID ? instance : geometry;
  out.primitive = RTCHitN_primID(hit, N, i);
  out.u = RTCHitN_u(hit, N, i);
  out.v = RTCHitN_v(hit, N, i);
  out.ngObject = {RTCHitN_Ng_x(hit, N, i), RTCHitN_Ng_y(hit, N, i), RTCHitN_Ng_z(hit, N, i)};
  return out;
}

// An intersect context that carries the caller's filter; Embree hands it back to the callback.
// `rays` are the caller's, indexed by the Embree ray's id (its lane in the packet).
struct FilterContext {
  RTCIntersectContext context;  // must stay first: Embree sees a pointer to it
  const HitFilter* filter = nullptr;
  const Ray* rays = nullptr;
};

void runFilter(const RTCFilterFunctionNArguments* args) {
  const auto* context = reinterpret_cast<const FilterContext*>(args->context);
  if (!context->filter) return;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    Ray ray = rayOf(args->ray, args->N, i);
    ray.key = context->rays[RTCRayN_id(args->ray, args->N, i)].key;
    if (!(*context->filter)(ray, hitOf(args->ray, args->hit, args->N, i))) args->valid[i] = 0;
  }
}

FilterContext makeContext(const HitFilter* filter, const Ray* rays, bool coherent) {
  FilterContext context;
  rtcInitIntersectContext(&context.context);
  if (coherent) context.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  if (filter && *filter) {
    context.context.filter = runFilter;
    context.filter = filter;
    context.rays = rays;
  }
  return context;
}

// Lane i of the world ray, moved into the object space of record m: o_m = A^{-1}(o - t),
// d_m = A^{-1} d. The direction keeps its length ratio, so t is the same in both spaces.
void objectRay(const InstanceRecord& m, RTCRayN* world, unsigned N, unsigned i, RTCRay& out) {
  const glm::vec3 o =
      m.objectFromWorld * (glm::vec3(RTCRayN_org_x(world, N, i), RTCRayN_org_y(world, N, i),
                                     RTCRayN_org_z(world, N, i)) -
                           m.translation);
  const glm::vec3 d =
      m.objectFromWorld *
      glm::vec3(RTCRayN_dir_x(world, N, i), RTCRayN_dir_y(world, N, i), RTCRayN_dir_z(world, N, i));
  Ray ray;
  ray.origin = o;
  ray.direction = d;
  ray.tnear = RTCRayN_tnear(world, N, i);
  ray.tfar = RTCRayN_tfar(world, N, i);
  fillRay(ray, reinterpret_cast<RTCRayN*>(&out), 1, 0);
  out.mask = RTCRayN_mask(world, N, i);
  out.id = RTCRayN_id(world, N, i);  // the lane, by which the filter finds the caller's ray
}

void arrayBounds(const RTCBoundsFunctionArguments* args) {
  const auto* array = static_cast<const InstanceArray*>(args->geometryUserPtr);
  const Affine& worldFromObject = array->instances[array->instance(args->primID)].worldFromObject;
  const glm::mat3 A = linearOf(worldFromObject);
  // Both the box's image under A p + t (half extents |A| e) and the ball's (an ellipsoid, whose
  // half extent along axis i is r |row i of A|) hold the instance, so the box around the smaller
  // of the two does: the ball's is tighter for rotated and sheared round shapes. Float rounding
  // is covered by a relative margin, so the box never cuts off a sliver of the instance.
  const glm::vec3 c = A * array->centre + glm::vec3(worldFromObject.t);
  glm::vec3 e(0.f), rows(0.f);
  for (int col = 0; col < 3; ++col) {
    e += glm::abs(A[col]) * array->halfExtent[col];
    rows += A[col] * A[col];
  }
  e = glm::min(e, array->radius * glm::sqrt(rows));
  e = e * (1.f + 1e-5f) + 1e-6f * (glm::abs(c) + 1.f);
  *args->bounds_o = {c.x - e.x, c.y - e.y, c.z - e.z, 0.f, c.x + e.x, c.y + e.y, c.z + e.z, 0.f};
}

void arrayIntersect(const RTCIntersectFunctionNArguments* args) {
  const auto* array = static_cast<const InstanceArray*>(args->geometryUserPtr);
  const std::uint32_t instance = array->instance(args->primID);
  const InstanceRecord& m = array->records[instance];
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    RTCRayHit inner;
    objectRay(m, rays, args->N, i, inner.ray);
    clearHit(reinterpret_cast<RTCHitN*>(&inner.hit), 1, 0);
    args->context->instID[0] = instance;  // hits and filters inside see this instance
    rtcIntersect1(array->prototype, args->context, &inner);
    args->context->instID[0] = RTC_INVALID_GEOMETRY_ID;
    if (inner.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
    RTCRayN_tfar(rays, args->N, i) = inner.ray.tfar;
    RTCHitN_Ng_x(hits, args->N, i) = inner.hit.Ng_x;
    RTCHitN_Ng_y(hits, args->N, i) = inner.hit.Ng_y;
    RTCHitN_Ng_z(hits, args->N, i) = inner.hit.Ng_z;
    RTCHitN_u(hits, args->N, i) = inner.hit.u;
    RTCHitN_v(hits, args->N, i) = inner.hit.v;
    RTCHitN_primID(hits, args->N, i) = inner.hit.primID;
    RTCHitN_geomID(hits, args->N, i) = inner.hit.geomID;
    RTCHitN_instID(hits, args->N, i, 0) = instance;
  }
}

void arrayOccluded(const RTCOccludedFunctionNArguments* args) {
  const auto* array = static_cast<const InstanceArray*>(args->geometryUserPtr);
  const std::uint32_t instance = array->instance(args->primID);
  const InstanceRecord& m = array->records[instance];
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    RTCRay inner;
    objectRay(m, args->ray, args->N, i, inner);
    args->context->instID[0] = instance;
    rtcOccluded1(array->prototype, args->context, &inner);
    args->context->instID[0] = RTC_INVALID_GEOMETRY_ID;
    if (inner.tfar < 0.f)
      RTCRayN_tfar(args->ray, args->N, i) = -std::numeric_limits<float>::infinity();
  }
}

EmbreeHandle<RTCGeometryTy> newTriangleGeometry(RTCDevice device, const TriangleMesh& mesh) {
  EmbreeHandle<RTCGeometryTy> geometry(rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE));
  if (!geometry) return geometry;
  // Embree-owned buffers: it pads them as its SIMD loads need.
  auto* vertices = static_cast<float*>(
      rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                              3 * sizeof(float), mesh.positions.size()));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.triangles.size()));
  if (vertices && indices) {
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
      for (int k = 0; k < 3; ++k) vertices[3 * i + k] = mesh.positions[i][k];
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) indices[3 * i + k] = mesh.triangles[i][k];
  }
  rtcCommitGeometry(geometry.get());
  return geometry;
}

EmbreeHandle<RTCGeometryTy> newUnitSphereGeometry(RTCDevice device) {
  EmbreeHandle<RTCGeometryTy> geometry(rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT));
  if (!geometry) return geometry;
  auto* point = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
  if (point) {
    point[0] = point[1] = point[2] = 0.f;
    point[3] = 1.f;  // radius
  }
  rtcCommitGeometry(geometry.get());
  return geometry;
}

void setInstanceTransform(RTCGeometry geometry, const Affine& worldFromObject) {
  const glm::mat3 A = linearOf(worldFromObject);
  const glm::vec3 t(worldFromObject.t);
  float columns[12];  // FLOAT3X4_COLUMN_MAJOR: the columns of A, then t
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) columns[3 * c + r] = A[c][r];
  for (int r = 0; r < 3; ++r) columns[9 + r] = t[r];
  rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, columns);
}

// The largest distance of a vertex from `centre`.
float radiusAbout(const TriangleMesh& mesh, const glm::vec3& centre) {
  float squared = 0.f;
  for (const glm::vec3& p : mesh.positions)
    squared = std::max(squared, glm::dot(p - centre, p - centre));
  return std::sqrt(squared);
}

// Which prototypes some instance uses.
std::vector<bool> usedPrototypes(const Scene& scene) {
  std::vector<bool> used(scene.prototypes.size(), false);
  for (const Instance& instance : scene.instances) used[instance.prototype] = true;
  return used;
}

}  // namespace

EmbreeScene::EmbreeScene(EmbreeDevice& device, const Scene& scene, Mode mode, InstancePath path)
    : path_(path) {
  build(device, scene, mode);
  // After the build: its temporary primitive arrays are gone before the records take their
  // place, so the two never add up in the peak.
  records_ = makeInstanceTransforms(scene);
  for (const std::unique_ptr<InstanceArray>& array : arrays_)
    if (array) array->records = records_.data();
}

EmbreeScene::~EmbreeScene() = default;

void EmbreeScene::build(EmbreeDevice& device, const Scene& scene, Mode mode) {
  const auto start = std::chrono::steady_clock::now();
  native16_ =
      rtcGetDeviceProperty(device.handle(), RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0;
  const std::int64_t bytesBefore = device.bytesInUse();
  if (mode == Mode::kFlattened || path_ == InstancePath::kAuto)
    path_ = mode == Mode::kInstanced && scene.instances.size() >= kInstanceArrayThreshold
                ? InstancePath::kArrays
                : InstancePath::kNative;
  // Prototypes first, committed before any instance refers to them; then the instances; then
  // the top-level scene.
  addPrototypes(device, scene, mode);
  top_ = EmbreeHandle<RTCSceneTy>(rtcNewScene(device.handle()));
  device.throwIfError();
  rtcSetSceneFlags(top_.get(), path_ == InstancePath::kArrays
                                   ? RTCSceneFlags(kSceneFlags | RTC_SCENE_FLAG_COMPACT)
                                   : kSceneFlags);
  rtcSetSceneBuildQuality(top_.get(), RTC_BUILD_QUALITY_MEDIUM);
  if (path_ == InstancePath::kArrays)
    addInstanceArrays(device, scene);
  else
    addNativeInstances(device, scene, mode);
  rtcCommitScene(top_.get());
  device.throwIfError();
  buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  embreeBytes_ = device.bytesInUse() - bytesBefore;
}

void EmbreeScene::addPrototypes(EmbreeDevice& device, const Scene& scene, Mode mode) {
  RTCDevice dev = device.handle();
  const std::vector<bool> used = usedPrototypes(scene);
  prototypes_.reserve(scene.prototypes.size());
  for (std::size_t p = 0; p < scene.prototypes.size(); ++p) {
    const Prototype& prototype = scene.prototypes[p];
    const bool sphere = prototype.kind == PrototypeKind::kAnalyticSphere;
    prototypes_.emplace_back();
    if (!used[p] || (mode == Mode::kFlattened && !sphere)) continue;  // baked meshes: no scene
    prototypes_.back() = EmbreeHandle<RTCSceneTy>(rtcNewScene(dev));
    device.throwIfError();
    RTCScene s = prototypes_.back().get();
    rtcSetSceneFlags(s, kSceneFlags);
    const EmbreeHandle<RTCGeometryTy> geometry =
        sphere ? newUnitSphereGeometry(dev) : newTriangleGeometry(dev, prototype.mesh);
    device.throwIfError();
    rtcAttachGeometryByID(s, geometry.get(), 0);
    rtcCommitScene(s);
    device.throwIfError();
  }
}

// One Embree geometry per instance, attached under the instance index: an instance of the
// prototype scene, or (flattened) the baked mesh itself.
void EmbreeScene::addNativeInstances(EmbreeDevice& device, const Scene& scene, Mode mode) {
  RTCDevice dev = device.handle();
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& instance = scene.instances[i];
    EmbreeHandle<RTCGeometryTy> geometry;
    if (RTCScene prototype = prototypes_[instance.prototype].get()) {
      geometry = EmbreeHandle<RTCGeometryTy>(rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE));
      device.throwIfError();
      rtcSetGeometryInstancedScene(geometry.get(), prototype);
      setInstanceTransform(geometry.get(), instance.worldFromObject);
      rtcCommitGeometry(geometry.get());
    } else if (mode == Mode::kFlattened) {
      geometry = newTriangleGeometry(dev, scene.prototypes[instance.prototype].mesh);
    }
    device.throwIfError();
    rtcAttachGeometryByID(top_.get(), geometry.get(), static_cast<unsigned>(i));
    device.throwIfError();
  }
}

void EmbreeScene::addInstanceArrays(EmbreeDevice& device, const Scene& scene) {
  const std::size_t prototypes = scene.prototypes.size();
  std::vector<std::size_t> counts(prototypes, 0);
  for (const Instance& instance : scene.instances) ++counts[instance.prototype];
  arrays_.resize(prototypes);
  for (std::size_t p = 0; p < prototypes; ++p) {
    if (counts[p] == 0) continue;
    arrays_[p] = std::make_unique<InstanceArray>();
    InstanceArray& array = *arrays_[p];
    array.prototype = prototypes_[p].get();
    array.instances = scene.instances.data();
    const Prototype& prototype = scene.prototypes[p];
    if (prototype.kind == PrototypeKind::kAnalyticSphere) {
      array.halfExtent = glm::vec3(1.f);
      array.radius = 1.f;
    } else {
      const Bounds3 box = bounds(prototype.mesh);
      array.centre = glm::vec3(0.5 * (box.lo + box.hi));
      array.halfExtent = glm::vec3(0.5 * (box.hi - box.lo));
      array.radius = radiusAbout(prototype.mesh, array.centre);
    }
  }
  // Members: none needed when a prototype's instances are one contiguous run of the scene.
  const std::size_t n = scene.instances.size();
  std::vector<std::size_t> first(prototypes, n), last(prototypes, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t p = scene.instances[i].prototype;
    first[p] = std::min(first[p], i);
    last[p] = i;
  }
  for (std::size_t p = 0; p < prototypes; ++p)
    if (arrays_[p] && last[p] - first[p] + 1 != counts[p]) arrays_[p]->members.reserve(counts[p]);
  for (std::size_t i = 0; i < n; ++i) {
    InstanceArray& array = *arrays_[scene.instances[i].prototype];
    if (array.members.capacity() > 0) array.members.push_back(static_cast<std::uint32_t>(i));
  }
  for (std::size_t p = 0; p < prototypes; ++p) {
    if (!arrays_[p]) continue;
    arrays_[p]->first = static_cast<std::uint32_t>(first[p]);
    EmbreeHandle<RTCGeometryTy> geometry(rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_USER));
    device.throwIfError();
    rtcSetGeometryUserPrimitiveCount(geometry.get(), static_cast<unsigned>(counts[p]));
    rtcSetGeometryUserData(geometry.get(), arrays_[p].get());
    rtcSetGeometryBoundsFunction(geometry.get(), arrayBounds, nullptr);
    rtcSetGeometryIntersectFunction(geometry.get(), arrayIntersect);
    rtcSetGeometryOccludedFunction(geometry.get(), arrayOccluded);
    rtcCommitGeometry(geometry.get());
    rtcAttachGeometry(top_.get(), geometry.get());
    device.throwIfError();
  }
}

Hit EmbreeScene::intersect(const Ray& ray) const {
  return intersect(ray, HitFilter());
}

Hit EmbreeScene::intersect(const Ray& ray, const HitFilter& filter) const {
  FilterContext context = makeContext(&filter, &ray, false);
  RTCRayHit rayhit;
  fillRay(ray, reinterpret_cast<RTCRayN*>(&rayhit.ray), 1, 0);
  clearHit(reinterpret_cast<RTCHitN*>(&rayhit.hit), 1, 0);
  rtcIntersect1(top_.get(), &context.context, &rayhit);
  return hitOf(reinterpret_cast<RTCRayN*>(&rayhit.ray), reinterpret_cast<RTCHitN*>(&rayhit.hit), 1,
               0);
}

namespace {

// One rtcIntersect8 or rtcIntersect16 call over `count` <= N rays; the other lanes are inactive.
template <unsigned N, typename RayHitN, typename Intersect>
void tracePacket(RTCScene scene, const Ray* rays, Hit* hits, int count, const HitFilter* filter,
                 Intersect intersect) {
  FilterContext context = makeContext(filter, rays, true);
  alignas(4 * N) int valid[N];
  alignas(4 * N) RayHitN packet;
  auto* packetRays = reinterpret_cast<RTCRayN*>(&packet.ray);
  auto* packetHits = reinterpret_cast<RTCHitN*>(&packet.hit);
  for (unsigned k = 0; k < N; ++k) {
    const bool active = int(k) < count;
    valid[k] = active ? -1 : 0;
    fillRay(rays[active ? k : 0], packetRays, N, k);
    clearHit(packetHits, N, k);
  }
  intersect(valid, scene, &context.context, &packet);
  for (int k = 0; k < count; ++k) hits[k] = hitOf(packetRays, packetHits, N, unsigned(k));
}

}  // namespace

// Without native 16-wide packets (no AVX-512) Embree would trace rtcIntersect16 one ray at a
// time, so the 16 rays go as two packets of 8 instead.
void EmbreeScene::intersectPacket(const Ray* rays, Hit* hits, int count,
                                  const HitFilter* filter) const {
  static_assert(kPacketSize == 16, "the packet calls below are rtcIntersect16 or two of 8");
  if (native16_) {
    tracePacket<16, RTCRayHit16>(top_.get(), rays, hits, count, filter, rtcIntersect16);
    return;
  }
  for (int first = 0; first < count; first += 8)
    tracePacket<8, RTCRayHit8>(top_.get(), rays + first, hits + first, std::min(8, count - first),
                               filter, rtcIntersect8);
}

bool EmbreeScene::occluded(const Ray& ray) const {
  return occluded(ray, HitFilter());
}

bool EmbreeScene::occluded(const Ray& ray, const HitFilter& filter) const {
  FilterContext context = makeContext(&filter, &ray, false);
  RTCRay embreeRay;
  fillRay(ray, reinterpret_cast<RTCRayN*>(&embreeRay), 1, 0);
  rtcOccluded1(top_.get(), &context.context, &embreeRay);
  return embreeRay.tfar < 0.f;  // Embree sets tfar to -inf on a hit
}

float EmbreeScene::intersectDistance(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit;
  fillRay(ray, reinterpret_cast<RTCRayN*>(&rayhit.ray), 1, 0);
  clearHit(reinterpret_cast<RTCHitN*>(&rayhit.hit), 1, 0);
  rtcIntersect1(top_.get(), &context, &rayhit);
  return rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<float>::infinity()
                                                      : rayhit.ray.tfar;
}

}  // namespace covariant
