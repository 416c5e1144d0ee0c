#include <covariant/renderer/output_file.h>

#include <covariant/geometry/input_error.h>

#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

namespace covariant {

namespace fs = std::filesystem;

namespace {

// The file an output path names: symbolic links followed, so that a rename replaces the file
// and not the link. 40 hops, as Linux allows, before the path counts as a loop.
fs::path outputTarget(const std::string& path) {
  fs::path p(path);
  std::error_code ec;
  for (int hops = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    if (hops == 40) throw InputError(path, "too many levels of symbolic links");
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) throw InputError(path, "cannot read the symbolic link: " + ec.message());
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  return p;
}

fs::path folderOf(const fs::path& file) {
  fs::path parent = file.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

bool isStream(const fs::file_status& status) {
  return fs::is_character_file(status) || fs::is_fifo(status);
}

}  // namespace

void checkWritableTarget(const std::string& path, bool streamAllowed) {
  if (path.empty()) throw InputError("", "output path is empty");
  const fs::path target = outputTarget(path);
  std::error_code ec;
  const fs::file_status status = fs::status(target, ec);
  if (fs::is_directory(status)) throw InputError(path, "is a folder");
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    if (streamAllowed && isStream(status)) return;
    throw InputError(path, streamAllowed
                               ? "is neither a regular file nor a character device or pipe"
                               : "is not a regular file (a device, pipe or socket), which the "
                                 "finished image cannot replace");
  }
  const fs::path folder = folderOf(target);
  if (!fs::exists(folder, ec))
    throw InputError(path, "output folder " + folder.string() + " does not exist");
  if (!fs::is_directory(folder, ec)) throw InputError(path, folder.string() + " is not a folder");
  if (::access(folder.c_str(), W_OK) != 0)
    throw InputError(path, "output folder " + folder.string() + " is not writable");
}

std::string temporarySibling(const std::string& path) {
  std::random_device entropy;
  const fs::path target = outputTarget(path);
  return (folderOf(target) / ("." + target.stem().string() + ".tmp" + std::to_string(entropy()) +
                              target.extension().string()))
      .string();
}

void commitTemporary(const std::string& temporary, const std::string& path) {
  std::error_code ec;
  fs::rename(temporary, outputTarget(path), ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw std::runtime_error(path + ": cannot move the finished file into place: " + ec.message());
  }
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  checkWritableTarget(path, true);
  std::error_code ec;
  if (isStream(fs::status(outputTarget(path), ec))) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw std::runtime_error(path + ": writing failed: " + std::strerror(errno));
    return;
  }
  const std::string temporary = temporarySibling(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      const std::string reason = std::strerror(errno);
      fs::remove(temporary, ec);
      throw std::runtime_error(path + ": writing failed: " + reason);
    }
  }
  commitTemporary(temporary, path);
}

}  // namespace covariant
