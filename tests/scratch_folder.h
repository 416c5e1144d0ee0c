#pragma once

// A fresh folder per test under the system's temporary folder, removed afterwards, and the one
// way tests read a file's bytes.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace covariant::test {

// The bytes of a file; empty when it cannot be read.
inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A fresh folder per test, removed afterwards.
struct ScratchFolder {
  std::filesystem::path path;
  explicit ScratchFolder(const std::string& name) {
    path = std::filesystem::temp_directory_path() /
           ("covariant_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchFolder() { std::filesystem::remove_all(path); }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

}  // namespace covariant::test
