#include <covariant/scenes/obj_reader.h>

#include <covariant/util/input_error.h>
#include <covariant/util/input_file.h>

#include <tiny_obj_loader.h>
#include <cctype>
#include <cerrno>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace covariant {

namespace {

// One line of the file as tinyobjloader sees it: lines end at "\n", "\r" or "\r\n", trailing
// blanks are trimmed, and a NUL ends the content.
struct Line {
  std::size_t number = 0;
  std::size_t begin = 0;  // byte offsets into the text
  std::size_t end = 0;
};

template <typename F>
void forEachLine(const std::string& text, F&& f) {
  std::size_t number = 1;
  for (std::size_t begin = 0; begin < text.size(); ++number) {
    std::size_t end = text.find_first_of("\r\n", begin);
    if (end == std::string::npos) end = text.size();
    const std::size_t next = end + (text.compare(end, 2, "\r\n") == 0 ? 2 : 1);
    const std::size_t nul = text.find('\0', begin);
    if (nul < end) end = nul;
    while (end > begin && (text[end - 1] == ' ' || text[end - 1] == '\t')) --end;
    f(Line{number, begin, end});
    begin = next;
  }
}

bool isBlank(char c) {
  return c == ' ' || c == '\t';
}

// The statement keyword of a line ("v", "vn", "f" ...) and where its arguments start.
std::string_view keywordOf(const std::string& text, const Line& line, std::size_t& arguments) {
  std::size_t i = line.begin;
  while (i < line.end && isBlank(text[i])) ++i;
  std::size_t j = i;
  while (j < line.end && !isBlank(text[j])) ++j;
  arguments = j;
  // tinyobjloader requires a blank after the keyword; "f" alone at the end of a line is nothing.
  if (j >= line.end) return {};
  return std::string_view(text).substr(i, j - i);
}

// Blank-separated words of [begin, end), with their offsets.
struct Word {
  std::size_t offset;
  std::string_view text;
};

std::vector<Word> wordsOf(const std::string& text, std::size_t begin, std::size_t end) {
  std::vector<Word> words;
  for (std::size_t i = begin; i < end;) {
    while (i < end && (isBlank(text[i]) || text[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < end && !isBlank(text[j]) && text[j] != '\r') ++j;
    if (j > i) words.push_back({i, std::string_view(text).substr(i, j - i)});
    i = j;
  }
  return words;
}

// The decimal syntax tinyobjloader's number parser accepts: [+-]digits[.digits][(e|E)[+-]digits].
bool isDecimal(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exponent = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exponent;
    if (exponent == 0) return false;
  }
  return i == s.size();
}

struct Counts {
  long positions = 0, normals = 0, texcoords = 0;
};

// Checks every statement the mesh is built from before tinyobjloader sees the file, so that
// each problem is reported at FILE:LINE:COL. tinyobjloader itself reads indices with atoi
// (overflow wraps into valid-looking relative indices), turns unparsable numbers into 0 and
// stores a face's corner count in a byte; none of that may pass silently.
class ObjChecker {
 public:
  ObjChecker(const std::string& path, const std::string& text) : path_(path), text_(text) {}

  void run() {
    // Positive indices may refer to vertices defined further down (tinyobjloader allows it),
    // so the totals come first.
    forEachLine(text_, [&](const Line& line) {
      std::size_t arguments = 0;
      const std::string_view keyword = keywordOf(text_, line, arguments);
      if (keyword == "v") ++total_.positions;
      if (keyword == "vn") ++total_.normals;
      if (keyword == "vt") ++total_.texcoords;
    });
    forEachLine(text_, [&](const Line& line) { check(line); });
  }

 private:
  [[noreturn]] void fail(const Line& line, std::size_t offset, const std::string& message) const {
    std::size_t column = 1;
    for (std::size_t i = line.begin; i < offset; ++i)
      if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;
    throw InputError(path_ + ":" + std::to_string(line.number) + ":" + std::to_string(column),
                     message);
  }

  void check(const Line& line) {
    std::size_t arguments = 0;
    const std::string_view keyword = keywordOf(text_, line, arguments);
    if (keyword == "v") {
      checkNumbers(line, arguments, "vertex");
      ++soFar_.positions;
    } else if (keyword == "vn") {
      checkNumbers(line, arguments, "normal");
      ++soFar_.normals;
    } else if (keyword == "vt") {
      ++soFar_.texcoords;
    } else if (keyword == "f") {
      checkFace(line, arguments);
    }
  }

  // x y z, each a finite number that single precision can hold; more (w, colours) may follow.
  void checkNumbers(const Line& line, std::size_t begin, const char* what) const {
    const std::vector<Word> words = wordsOf(text_, begin, line.end);
    if (words.size() < 3)
      fail(line, words.empty() ? begin : words.back().offset,
           std::string("a ") + what + " needs three coordinates, got " +
               std::to_string(words.size()));
    for (std::size_t k = 0; k < 3; ++k) {
      const Word& w = words[k];
      if (!isDecimal(w.text))
        fail(line, w.offset, std::string("expected a number, got '") + std::string(w.text) + "'");
      const double x = std::strtod(std::string(w.text).c_str(), nullptr);
      if (!std::isfinite(x) || std::abs(x) > double(FLT_MAX))
        fail(line, w.offset,
             std::string(what) + " coordinate " + std::string(w.text) +
                 " is out of single-precision range");
    }
  }

  void checkFace(const Line& line, std::size_t begin) const {
    const std::vector<Word> corners = wordsOf(text_, begin, line.end);
    // Faces of fewer than three corners are dropped by tinyobjloader, as lines would be.
    if (corners.size() > 255)
      fail(line, corners.front().offset,
           "a face has " + std::to_string(corners.size()) + " corners, at most 255 are supported");
    for (const Word& corner : corners) checkCorner(line, corner);
  }

  // v, v/vt, v//vn or v/vt/vn.
  void checkCorner(const Line& line, const Word& corner) const {
    std::size_t field = 0, start = 0;
    const std::string_view s = corner.text;
    for (std::size_t i = 0; i <= s.size(); ++i) {
      if (i < s.size() && s[i] != '/') continue;
      if (field > 2)
        fail(line, corner.offset + start, "a face corner has at most three indices (v/vt/vn)");
      const std::string_view value = s.substr(start, i - start);
      // An empty texture index is allowed before a normal index ("1//3"), nowhere else.
      if (!(value.empty() && field == 1 && i < s.size()))
        checkIndex(line, corner.offset + start, value, field);
      ++field;
      start = i + 1;
    }
  }

  void checkIndex(const Line& line, std::size_t offset, std::string_view value,
                  std::size_t field) const {
    static const char* const kNames[] = {"vertex", "texture coordinate", "normal"};
    const long soFar[] = {soFar_.positions, soFar_.texcoords, soFar_.normals};
    const long total[] = {total_.positions, total_.texcoords, total_.normals};
    const std::string name = kNames[field];
    std::size_t i = (!value.empty() && (value[0] == '-' || value[0] == '+')) ? 1 : 0;
    bool digits = i < value.size();
    for (; i < value.size(); ++i) digits &= std::isdigit(static_cast<unsigned char>(value[i])) != 0;
    if (!digits)
      fail(line, offset, "expected a " + name + " index, got '" + std::string(value) + "'");
    errno = 0;
    const long long index = std::strtoll(std::string(value).c_str(), nullptr, 10);
    if (errno == ERANGE || index > INT_MAX || index < -static_cast<long long>(INT_MAX))
      fail(line, offset, name + " index " + std::string(value) + " is out of range");
    if (index == 0) fail(line, offset, name + " index 0: OBJ indices start at 1");
    if (index < 0 && -index > soFar[field])
      fail(line, offset,
           "relative " + name + " index " + std::to_string(index) + " reaches before the first " +
               name + " (" + std::to_string(soFar[field]) + " so far)");
    if (index > total[field])
      fail(line, offset,
           name + " index " + std::to_string(index) + " is out of range (the file has " +
               std::to_string(total[field]) + ")");
  }

  const std::string& path_;
  const std::string& text_;
  Counts total_, soFar_;
};

// The mesh's vertices: one per distinct (position, normal, texture coordinate) of the faces'
// corners. Normals are used only when every corner has one, texture coordinates likewise; OBJ's
// v runs up the image, so it is stored as 1 - v (the renderer's v runs down, as glTF's).
class CornerVertices {
 public:
  CornerVertices(const tinyobj::attrib_t& attrib, bool normals, bool texcoords, TriangleMesh& mesh,
                 const std::string& path)
      : attrib_(attrib), normals_(normals), texcoords_(texcoords), mesh_(mesh), path_(path) {}

  unsigned vertex(const tinyobj::index_t& index) {
    // ObjChecker has proved every index in range; this guards against a parser that disagrees.
    if (index.vertex_index < 0 || index.vertex_index >= count(attrib_.vertices, 3) ||
        (normals_ && index.normal_index >= count(attrib_.normals, 3)) ||
        (texcoords_ && index.texcoord_index >= count(attrib_.texcoords, 2)))
      throw InputError(path_, "invalid OBJ: a face index is out of range");
    const Key key{index.vertex_index, normals_ ? index.normal_index : -1,
                  texcoords_ ? index.texcoord_index : -1};
    auto [it, inserted] = vertices_.emplace(key, static_cast<unsigned>(mesh_.positions.size()));
    if (inserted) add(key);
    return it->second;
  }

 private:
  struct Key {
    int position, normal, texcoord;
    bool operator==(const Key& o) const {
      return position == o.position && normal == o.normal && texcoord == o.texcoord;
    }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      const std::uint64_t h =
          (std::uint64_t(std::uint32_t(k.position)) << 32 | std::uint32_t(k.normal)) ^
          (std::uint64_t(std::uint32_t(k.texcoord)) * 0x9E3779B97F4A7C15ull);
      return std::hash<std::uint64_t>()(h);
    }
  };

  static int count(const std::vector<float>& values, std::size_t components) {
    return static_cast<int>(values.size() / components);
  }

  void add(const Key& key) {
    const float* p = &attrib_.vertices[3 * static_cast<std::size_t>(key.position)];
    mesh_.positions.emplace_back(p[0], p[1], p[2]);
    if (key.normal >= 0) {
      const float* q = &attrib_.normals[3 * static_cast<std::size_t>(key.normal)];
      mesh_.normals.emplace_back(q[0], q[1], q[2]);
    }
    if (key.texcoord >= 0) {
      const float* t = &attrib_.texcoords[2 * static_cast<std::size_t>(key.texcoord)];
      mesh_.texcoords[0].emplace_back(t[0], 1.f - t[1]);
    }
  }

  const tinyobj::attrib_t& attrib_;
  const bool normals_, texcoords_;
  TriangleMesh& mesh_;
  const std::string& path_;
  std::unordered_map<Key, unsigned, KeyHash> vertices_;
};

}  // namespace

ObjReadResult readObj(const std::string& path, std::uint64_t maxBytes) {
  return readObjFromString(readInputFile(path, maxBytes), path);
}

ObjReadResult readObjFromString(const std::string& text, const std::string& path) {
  ObjChecker(path, text).run();
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;  // fan-triangulated below, keeping each face's winding
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  // Materials are not used; an empty MTL text keeps tinyobjloader from opening other files.
  if (!reader.ParseFromString(text, "", config)) {
    std::string message = reader.Error();
    while (!message.empty() && (message.back() == '\n' || message.back() == '\r'))
      message.pop_back();
    throw InputError(path, "invalid OBJ: " + message);
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();

  bool allCornersHaveNormals = true, allCornersHaveTexcoords = true;
  for (const auto& shape : reader.GetShapes())
    for (const auto& index : shape.mesh.indices) {
      allCornersHaveNormals &= index.normal_index >= 0;
      allCornersHaveTexcoords &= index.texcoord_index >= 0;
    }

  ObjReadResult result;
  TriangleMesh& mesh = result.mesh;
  CornerVertices corners(attrib, allCornersHaveNormals, allCornersHaveTexcoords, mesh, path);
  for (const auto& shape : reader.GetShapes()) {
    std::size_t offset = 0;
    for (const unsigned char arity : shape.mesh.num_face_vertices) {
      std::vector<unsigned> face;
      for (unsigned k = 0; k < arity; ++k)
        face.push_back(corners.vertex(shape.mesh.indices[offset + k]));
      offset += arity;
      for (unsigned k = 1; k + 1 < face.size(); ++k)
        mesh.triangles.emplace_back(face[0], face[k], face[k + 1]);
    }
  }
  // tinyobjloader's own number parser may round a coordinate near FLT_MAX up to infinity.
  for (const glm::vec3& p : mesh.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(path, "vertex position is not finite");
  for (const glm::vec2& uv : mesh.texcoords[0])
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y))
      throw InputError(path, "texture coordinate is not finite");
  result.skippedDegenerate = removeDegenerateTriangles(mesh);
  if (mesh.triangles.empty())
    throw InputError(path,
                     result.skippedDegenerate ? "every triangle has zero area" : "no triangles");
  return result;
}

}  // namespace covariant
