#include <covariant/util/output_file.h>

#include <covariant/util/input_error.h>

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

namespace covariant {

namespace fs = std::filesystem;

namespace {

// Where an output path leads. Symbolic links are followed, so that a rename replaces the file
// and not the link (40 hops, as Linux allows, before the path counts as a loop). `direct` marks
// a target that must be written into and never renamed over: a device, a pipe or a socket, or
// anything reached through one of this process's descriptor links (/dev/stdout, /dev/fd/N,
// /proc/self/fd/N), which may be the file a shell redirected stdout to.
struct OutputTarget {
  fs::path file;
  fs::file_status status;  // of what the path leads to, as the kernel follows it
  bool direct = false;
};

bool isStream(const fs::file_status& status) {
  return fs::is_character_file(status) || fs::is_fifo(status) || fs::is_socket(status);
}

OutputTarget outputTarget(const std::string& path) {
  OutputTarget target;
  target.file = fs::path(path);
  std::error_code ec;
  for (int hops = 0; fs::is_symlink(fs::symlink_status(target.file, ec)); ++hops) {
    if (hops == 40) throw InputError(path, "too many levels of symbolic links");
    // A descriptor link: its text ("pipe:[123]") is no path, and the file it names is the one
    // the descriptor has open. /dev/fd and /dev/stdout lead here through /proc/self.
    const fs::path folder = target.file.has_parent_path() ? target.file.parent_path() : ".";
    if (fs::weakly_canonical(folder, ec).string().rfind("/proc/", 0) == 0) {
      target.direct = true;
      break;
    }
    const fs::path link = fs::read_symlink(target.file, ec);
    if (ec) throw InputError(path, "cannot read the symbolic link: " + ec.message());
    target.file = link.is_absolute() ? link : target.file.parent_path() / link;
  }
  target.status = fs::status(path, ec);
  target.direct = target.direct || isStream(target.status);
  return target;
}

fs::path folderOf(const fs::path& file) {
  fs::path parent = file.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

}  // namespace

void checkWritableTarget(const std::string& path, bool streamAllowed) {
  if (path.empty()) throw InputError("", "output path is empty");
  const OutputTarget target = outputTarget(path);
  if (fs::is_directory(target.status)) throw InputError(path, "is a folder");
  if (target.direct) {
    if (streamAllowed) return;
    throw InputError(path,
                     "is not a regular file (a device, a pipe, or a descriptor such as "
                     "/dev/stdout), which the finished image cannot replace");
  }
  if (fs::exists(target.status) && !fs::is_regular_file(target.status))
    throw InputError(path, "is not a regular file");
  const fs::path folder = folderOf(target.file);
  std::error_code ec;
  if (!fs::exists(folder, ec))
    throw InputError(path, "output folder " + folder.string() + " does not exist");
  if (!fs::is_directory(folder, ec)) throw InputError(path, folder.string() + " is not a folder");
  if (::access(folder.c_str(), W_OK) != 0)
    throw InputError(path, "output folder " + folder.string() + " is not writable");
}

std::string temporarySibling(const std::string& path) {
  std::random_device entropy;
  const fs::path target = outputTarget(path).file;
  return (folderOf(target) / ("." + target.stem().string() + ".tmp" + std::to_string(entropy()) +
                              target.extension().string()))
      .string();
}

void commitTemporary(const std::string& temporary, const std::string& path) {
  std::error_code ec;
  fs::rename(temporary, outputTarget(path).file, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw std::runtime_error(path + ": cannot move the finished file into place: " + ec.message());
  }
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  checkWritableTarget(path, true);
  std::error_code ec;
  if (outputTarget(path).direct) {
    // Appended, after what this process printed, so that `--json /dev/stdout > file` keeps the
    // table and adds the JSON.
    std::fflush(stdout);
    std::ofstream out(path, std::ios::binary | std::ios::app);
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
