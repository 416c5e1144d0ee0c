#include "mesh_spec.h"

#include <covariant/geometry/shapes.h>
#include <covariant/scenes/gltf_loader.h>
#include <covariant/scenes/obj_reader.h>
#include <covariant/util/input_error.h>
#include <covariant/util/input_file.h>

#include <utility>

#include "json_document.h"
#include "pointer_error.h"

namespace covariant {

namespace {

constexpr int kMaxSegments = 4096;
constexpr int kMaxBezierResolution = 2048;

MeshSpec parseFileMesh(MeshSpec spec, const JsonNode& node, const std::filesystem::path& folder) {
  node.expectObject({"file"});
  const JsonNode file = node.at("file");
  spec.file = fileRelativeTo(file, folder);
  const bool gltf = isGltfPath(spec.file);
  if (!gltf && fileExtension(spec.file) != ".obj")
    file.fail("unsupported mesh format (expected .obj, .gltf or .glb)");
  spec.source = gltf ? MeshSource::kGltf : MeshSource::kFile;
  return spec;
}

void parseSphere(MeshSpec& spec, const JsonNode& node) {
  node.expectObject({"shape", "segments"});
  spec.source = MeshSource::kSphere;
  if (auto segments = node.find("segments")) {
    segments->arraySize(2);
    spec.around = segments->at(0).integer(3, kMaxSegments);
    spec.down = segments->at(1).integer(2, kMaxSegments);
  }
}

void parseBezierPatch(MeshSpec& spec, const JsonNode& node) {
  node.expectObject({"shape", "control_points", "resolution"});
  spec.source = MeshSource::kBezierPatch;
  spec.controlPoints = defaultBezierControlPoints();
  if (auto points = node.find("control_points")) {
    points->arraySize(16);
    for (std::size_t i = 0; i < 16; ++i) spec.controlPoints[i] = points->at(i).point();
  }
  if (auto resolution = node.find("resolution"))
    spec.resolution = resolution->integer(1, kMaxBezierResolution);
}

Prototype objPrototype(const MeshSpec& spec, const std::string& file, std::uint64_t maxFileBytes) {
  Prototype prototype;
  try {
    ObjReadResult result = readObj(spec.file, maxFileBytes);
    prototype.mesh = std::move(result.mesh);
    prototype.skippedDegenerate = result.skippedDegenerate;
  } catch (const InputError& e) {
    throw PointerError(file, spec.pointer + "/file", e.what());
  } catch (const ResourceError& e) {
    throw ResourceError(locationOf(file, spec.pointer + "/file") + ": " + e.what());
  }
  return prototype;
}

}  // namespace

MeshSpec parseMesh(const std::string& name, const JsonNode& node,
                   const std::filesystem::path& folder) {
  MeshSpec spec;
  spec.name = name;
  spec.pointer = node.pointer();
  node.requireTypeObject();
  const bool hasShape = node.json().contains("shape"), hasFile = node.json().contains("file");
  if (hasShape == hasFile) node.fail("a mesh needs exactly one of \"shape\" or \"file\"");
  if (hasFile) return parseFileMesh(std::move(spec), node, folder);
  const JsonNode shape = node.at("shape");
  const std::string& kind = shape.string();
  if (kind == "cube") {
    node.expectObject({"shape"});
    spec.source = MeshSource::kCube;
  } else if (kind == "plane") {
    node.expectObject({"shape"});
    spec.source = MeshSource::kPlane;
  } else if (kind == "ellipsoid-exact") {
    node.expectObject({"shape"});
    spec.source = MeshSource::kEllipsoidExact;
  } else if (kind == "sphere") {
    parseSphere(spec, node);
  } else if (kind == "bezier-patch") {
    parseBezierPatch(spec, node);
  } else {
    shape.fail("unknown shape " + inQuotes(kind) +
               " (expected cube, sphere, plane, bezier-patch or ellipsoid-exact)");
  }
  return spec;
}

Prototype buildPrototype(const MeshSpec& spec, const std::string& file,
                         std::uint64_t maxFileBytes) {
  Prototype prototype;
  switch (spec.source) {
    case MeshSource::kCube:
      prototype.mesh = makeCube();
      break;
    case MeshSource::kSphere:
      prototype.mesh = makeSphere(spec.around, spec.down, /*texcoords=*/true);
      break;
    case MeshSource::kPlane:
      prototype.mesh = makePlane();
      break;
    case MeshSource::kBezierPatch:
      prototype.mesh = makeBezierPatch(spec.controlPoints, spec.resolution);
      prototype.skippedDegenerate = removeDegenerateTriangles(prototype.mesh);
      break;
    case MeshSource::kEllipsoidExact:
      prototype.kind = PrototypeKind::kAnalyticSphere;
      break;
    case MeshSource::kFile:
      prototype = objPrototype(spec, file, maxFileBytes);
      break;
    case MeshSource::kGltf:  // several prototypes: the loader takes the import's
      break;
  }
  prototype.name = spec.name;
  return prototype;
}

}  // namespace covariant
