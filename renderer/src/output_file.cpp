#include <covariant/renderer/output_file.h>

#include <covariant/geometry/input_error.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <unistd.h>

namespace covariant {

namespace fs = std::filesystem;

namespace {

fs::path folderOf(const std::string& path) {
  fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

}  // namespace

void checkWritableTarget(const std::string& path) {
  if (path.empty()) throw InputError("", "output path is empty");
  const fs::path folder = folderOf(path);
  std::error_code ec;
  if (!fs::exists(folder, ec)) throw InputError(path, "output folder " + folder.string() + " does not exist");
  if (!fs::is_directory(folder, ec)) throw InputError(path, folder.string() + " is not a folder");
  if (fs::is_directory(path, ec)) throw InputError(path, "is a folder");
  if (::access(folder.c_str(), W_OK) != 0)
    throw InputError(path, "output folder " + folder.string() + " is not writable");
}

std::string temporarySibling(const std::string& path) {
  std::random_device entropy;
  const fs::path target(path);
  return (folderOf(path) / ("." + target.stem().string() + ".tmp" + std::to_string(entropy()) +
                            target.extension().string()))
      .string();
}

void commitTemporary(const std::string& temporary, const std::string& path) {
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw std::runtime_error(path + ": cannot move the finished file into place: " + ec.message());
  }
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  checkWritableTarget(path);
  const std::string temporary = temporarySibling(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(temporary, ec);
      throw std::runtime_error(path + ": writing failed");
    }
  }
  commitTemporary(temporary, path);
}

}  // namespace covariant
