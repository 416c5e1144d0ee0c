#include <covariant/report/info_report.h>

#include <nlohmann/json.hpp>

namespace covariant {

namespace {

const char* yesNo(bool b) {
  return b ? "yes" : "no";
}

void printVector(std::FILE* out, const char* label, const glm::dvec3& v) {
  std::fprintf(out, "%-22s[%.6g, %.6g, %.6g]\n", label, v.x, v.y, v.z);
}

void printBoundsAndCamera(std::FILE* out, const Scene& scene) {
  const Bounds3 world = worldBounds(scene);
  if (world.empty()) {
    std::fprintf(out, "bounds                none (no instances)\n");
  } else {
    printVector(out, "bounds min", world.lo);
    printVector(out, "bounds max", world.hi);
  }
  const Camera& c = scene.camera;
  printVector(out, "camera eye", c.eye);
  printVector(out, "camera look_at", c.lookAt);
  printVector(out, "camera up", c.up);
  std::fprintf(out, "camera fov_y_deg      %.6g\n", c.fovYDeg);
  std::fprintf(out, "camera resolution     %dx%d\n", c.width, c.height);
}

nlohmann::ordered_json vec3(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

nlohmann::ordered_json instanceJson(const Scene& scene, std::size_t i) {
  const InstanceInfo row = describeInstanceTransform(scene, i);
  nlohmann::ordered_json json = {{"index", i},
                                 {"pointer", scene.pointerOf(i)},
                                 {"mesh", row.mesh},
                                 {"class", std::string(toString(row.transform.metric))},
                                 {"mirror", row.transform.mirror},
                                 {"determinant", row.determinant},
                                 {"condition_number", row.conditionNumber}};
  const std::string name = scene.nameOf(i);
  if (!name.empty()) json["name"] = name;
  return json;
}

nlohmann::ordered_json boundsJson(const Scene& scene) {
  const Bounds3 world = worldBounds(scene);
  if (world.empty()) return nullptr;
  return {{"min", vec3(world.lo)}, {"max", vec3(world.hi)}};
}

nlohmann::ordered_json cameraJson(const Camera& c) {
  return {{"eye", vec3(c.eye)},
          {"look_at", vec3(c.lookAt)},
          {"up", vec3(c.up)},
          {"fov_y_deg", c.fovYDeg},
          {"resolution", {c.width, c.height}}};
}

}  // namespace

void printSceneSummary(std::FILE* out, const std::string& path, const Scene& scene,
                       const SceneInfo& info) {
  std::fprintf(out, "scene                 %s\n", path.c_str());
  std::fprintf(out, "prototypes            %zu\n", info.prototypes);
  std::fprintf(out, "instances             %zu\n", info.instances);
  std::fprintf(out, "triangles unique      %zu\n", info.trianglesUnique);
  std::fprintf(out, "triangles instanced   %zu\n", info.trianglesInstanced);
  std::fprintf(out, "rigid                 %zu\n", info.rigid);
  std::fprintf(out, "similarity            %zu\n", info.similarity);
  std::fprintf(out, "anisotropic           %zu\n", info.anisotropic);
  std::fprintf(out, "mirror (det < 0)      %zu\n", info.mirror);
  if (info.skippedDegenerate)
    std::fprintf(out, "zero-area triangles   %zu (skipped)\n", info.skippedDegenerate);
  if (info.instances)
    std::fprintf(out, "worst condition       %.6g (%s)\n", info.worstConditionNumber,
                 scene.describeInstance(info.worstConditionInstance).c_str());
  printBoundsAndCamera(out, scene);
}

void printInstanceTable(std::FILE* out, const Scene& scene) {
  std::fprintf(out, "%-9s %-16s %-12s %-6s %12s %12s  %s\n", "instance", "mesh", "class", "mirror",
               "det", "condition", "where");
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const InstanceInfo row = describeInstanceTransform(scene, i);
    std::fprintf(out, "%-9zu %-16s %-12s %-6s %12.6g %12.6g  %s\n", i, row.mesh.c_str(),
                 std::string(toString(row.transform.metric)).c_str(), yesNo(row.transform.mirror),
                 row.determinant, row.conditionNumber, scene.describeInstance(i).c_str());
  }
}

std::string infoJson(const std::string& path, const Scene& scene, const SceneInfo& info,
                     bool instances) {
  nlohmann::ordered_json json = {{"scene", path},
                                 {"prototypes", info.prototypes},
                                 {"instances", info.instances},
                                 {"triangles_unique", info.trianglesUnique},
                                 {"triangles_instanced", info.trianglesInstanced},
                                 {"rigid", info.rigid},
                                 {"similarity", info.similarity},
                                 {"anisotropic", info.anisotropic},
                                 {"mirror", info.mirror},
                                 {"bounds", boundsJson(scene)},
                                 {"camera", cameraJson(scene.camera)}};
  std::string text = json.dump(2);
  if (!instances) return text + "\n";
  // One row at a time: a document of millions of objects would cost about a kilobyte each.
  text.erase(text.rfind('\n'));
  text += ",\n  \"instance_list\": [";
  for (std::size_t i = 0; i < scene.instances.size(); ++i)
    text += (i ? ",\n    " : "\n    ") + instanceJson(scene, i).dump();
  return text + (scene.instances.empty() ? "]\n}\n" : "\n  ]\n}\n");
}

}  // namespace covariant
