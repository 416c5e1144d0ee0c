#include <covariant/renderer/culling.h>

#include <covariant/renderer/camera.h>
#include <covariant/renderer/spread.h>

#include <algorithm>
#include <chrono>
#include <iterator>
#include <nlohmann/json.hpp>

namespace covariant {

namespace {

// Keeps the compiler from dropping work whose result is otherwise unused (setupOnly).
template <typename T>
void escape(const T& value) {
  asm volatile("" : : "r"(&value) : "memory");
}

// Calls f with the setup function of `space`; the per-triangle test follows from its type.
template <typename F>
void withSetup(CullSpace space, F&& f) {
  switch (space) {
    case CullSpace::kModeling:
      f(setupObjectSpaceCull);
      return;
    case CullSpace::kWorld:
      f(setupWorldSpaceCull);
      return;
    case CullSpace::kViewing:
      f(setupViewingSpaceCull);
      return;
    case CullSpace::kClipping:
      f(setupClippingSpaceCull);
      return;
  }
}

using Clock = std::chrono::steady_clock;

// Seconds per call of `pass`, repeated until minSeconds have gone by.
template <typename Pass>
double secondsPerPass(double minSeconds, Pass&& pass) {
  const auto start = Clock::now();
  long passes = 0;
  double elapsed = 0.0;
  do {
    pass();
    ++passes;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < minSeconds);
  return elapsed / double(passes);
}

}  // namespace

CullCamera cullCameraOf(const Camera& camera) {
  const PinholeCamera pinhole(camera, camera.width, camera.height);
  return makeCullCamera(camera.eye, pinhole.viewFromWorld(), pinhole.clipFromView());
}

CullWorkload::CullWorkload(const Scene& scene) : scene_(scene), planes_(scene.prototypes.size()) {
  for (std::size_t p = 0; p < scene.prototypes.size(); ++p) {
    const Prototype& prototype = scene.prototypes[p];
    if (prototype.kind != PrototypeKind::kTriangles) continue;
    const TriangleMesh& mesh = prototype.mesh;
    planes_[p].reserve(mesh.triangleCount());
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
      planes_[p].push_back(planeOfTriangle(mesh, t));
  }
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const std::uint32_t prototype = scene.instances[i].prototype;
    if (scene.prototypes[prototype].kind != PrototypeKind::kTriangles) {
      ++skipped_;
      continue;
    }
    instances_.push_back(static_cast<std::uint32_t>(i));
    triangles_ += planes_[prototype].size();
  }
}

void CullWorkload::classify(CullSpace space, const CullCamera& camera,
                            std::vector<std::uint8_t>& flags) const {
  flags.resize(triangles_);
  withSetup(space, [&](auto setup) {
    std::uint8_t* out = flags.data();
    for (std::uint32_t i : instances_) {
      const Instance& instance = scene_.instances[i];
      const auto s = setup(instance.worldFromObject, camera);
      for (const Plane& plane : planes_[instance.prototype]) *out++ = backFacing(s, plane) ? 1 : 0;
    }
  });
}

void CullWorkload::setupOnly(CullSpace space, const CullCamera& camera) const {
  withSetup(space, [&](auto setup) {
    for (std::uint32_t i : instances_) escape(setup(scene_.instances[i].worldFromObject, camera));
  });
}

std::vector<std::uint8_t> CullWorkload::ties(const CullCamera& camera) const {
  std::vector<std::uint8_t> flags;
  flags.reserve(triangles_);
  for (std::uint32_t i : instances_) {
    const Instance& instance = scene_.instances[i];
    const ObjectSpaceCull modeling = setupObjectSpaceCull(instance.worldFromObject, camera);
    const WorldSpaceCull world = setupWorldSpaceCull(instance.worldFromObject, camera);
    const ViewingSpaceCull viewing = setupViewingSpaceCull(instance.worldFromObject, camera);
    const ClippingSpaceCull clipping = setupClippingSpaceCull(instance.worldFromObject, camera);
    for (const Plane& plane : planes_[instance.prototype]) {
      const EyeSide sides[] = {eyeSide(modeling, plane), eyeSide(world, plane),
                               eyeSide(viewing, plane), eyeSide(clipping, plane)};
      flags.push_back(isTie(sides) ? 1 : 0);
    }
  }
  return flags;
}

CullReport classifyBackFaces(const Scene& scene, const CullCamera& camera,
                             const CullTiming& timing) {
  const CullWorkload workload(scene);
  CullReport report;
  report.triangles = workload.triangles();
  report.instances = workload.instances();
  report.skippedInstances = workload.skippedInstances();

  constexpr std::size_t kSpaces = std::size(kAllCullSpaces);
  std::vector<std::uint8_t> flags[kSpaces];
  std::vector<double> passSeconds[kSpaces], setupSeconds[kSpaces];
  for (std::size_t k = 0; k < kSpaces; ++k) workload.classify(kAllCullSpaces[k], camera, flags[k]);
  // Spaces take turns within each sample, so that a slow phase of the machine hits all of them.
  if (report.triangles > 0)
    for (int sample = 0; sample < std::max(1, timing.samples); ++sample)
      for (std::size_t k = 0; k < kSpaces; ++k) {
        const CullSpace space = kAllCullSpaces[k];
        passSeconds[k].push_back(secondsPerPass(
            timing.minSampleSeconds, [&] { workload.classify(space, camera, flags[k]); }));
        setupSeconds[k].push_back(
            secondsPerPass(timing.minSampleSeconds, [&] { workload.setupOnly(space, camera); }));
      }

  for (std::size_t k = 0; k < kSpaces; ++k) {
    CullSpaceResult result;
    result.space = kAllCullSpaces[k];
    result.backFacing = std::size_t(std::count(flags[k].begin(), flags[k].end(), std::uint8_t{1}));
    if (report.triangles > 0) {
      result.nsPerTriangle = summarize(passSeconds[k]).median * 1e9 / double(report.triangles);
      result.setupNsPerInstance =
          summarize(setupSeconds[k]).median * 1e9 / double(report.instances);
    }
    report.spaces.push_back(result);
  }

  const std::vector<std::uint8_t> ties = workload.ties(camera);
  for (std::size_t t = 0; t < report.triangles; ++t) {
    if (ties[t]) {
      ++report.ties;
      continue;
    }
    for (std::size_t k = 1; k < kSpaces; ++k)
      if (flags[k][t] != flags[0][t]) {
        ++report.disagreements;
        break;
      }
  }
  return report;
}

std::string cullReportJson(const CullReport& report) {
  nlohmann::ordered_json j;
  j["triangles"] = report.triangles;
  nlohmann::ordered_json spaces = nlohmann::ordered_json::array();
  for (const CullSpaceResult& space : report.spaces)
    spaces.push_back({{"name", std::string(toString(space.space))},
                      {"back_facing", space.backFacing},
                      {"ns_per_triangle", space.nsPerTriangle},
                      {"setup_ns_per_instance", space.setupNsPerInstance}});
  j["spaces"] = spaces;
  j["disagreements"] = report.disagreements;
  j["ties"] = report.ties;
  j["tie_epsilon"] = kTieEpsilon;
  j["instances"] = report.instances;
  j["skipped_instances"] = report.skippedInstances;
  return j.dump(2) + "\n";
}

}  // namespace covariant
