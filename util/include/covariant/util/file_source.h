#pragma once

// Every question the loaders ask the file system (does this path exist, what is its canonical
// form, what does it hold) goes to one FileSource. By default that is the local file system; a
// distributed run records rank 0's answers and replays them on ranks that cannot see the files
// (docs/distributed.md), so that every rank builds the same scene through the same path checks.

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace covariant {

struct FileStatus {
  bool exists = false, regular = false, directory = false;
  std::optional<std::uint64_t> size;  // regular files whose size could be read
};

class FileSource {
 public:
  virtual ~FileSource() = default;
  virtual FileStatus status(const std::string& path) = 0;
  // std::filesystem::weakly_canonical of the absolute path; nullopt when it cannot be resolved.
  virtual std::optional<std::string> canonical(const std::string& path) = 0;
  // The whole file, with readInputFile's cap and errors (input_file.h).
  virtual std::string read(const std::string& path, std::uint64_t maxBytes) = 0;
};

// The source the loaders use now: localFiles() unless a ScopedFileSource is alive.
FileSource& fileSource();
FileSource& localFiles();

// Makes `source` the current one until destroyed (then the previous one is back). Loading is
// single-threaded: install it around a load, not while another thread loads.
class ScopedFileSource {
 public:
  explicit ScopedFileSource(FileSource& source);
  ~ScopedFileSource();
  ScopedFileSource(const ScopedFileSource&) = delete;
  ScopedFileSource& operator=(const ScopedFileSource&) = delete;

 private:
  FileSource* previous_;
};

// The answers of `inner`, remembered: serialize() is every question asked and what it was
// answered. Reads that failed are not kept (the load failed on this side anyway).
class RecordingFileSource final : public FileSource {
 public:
  explicit RecordingFileSource(FileSource& inner) : inner_(inner) {}
  FileStatus status(const std::string& path) override;
  std::optional<std::string> canonical(const std::string& path) override;
  std::string read(const std::string& path, std::uint64_t maxBytes) override;
  std::string serialize() const;

 private:
  FileSource& inner_;
  mutable std::mutex mutex_;
  std::map<std::string, FileStatus> statuses_;
  std::map<std::string, std::optional<std::string>> canonicals_;
  std::map<std::string, std::string> files_;
};

// Answers from a RecordingFileSource's serialize(): the recorded answer to a question asked
// there, "no such file" to any other. A read over `maxBytes` fails as readInputFile's would.
class ReplayFileSource final : public FileSource {
 public:
  // Throws InputError("recorded files", ...) when `serialized` is not a recording.
  explicit ReplayFileSource(const std::string& serialized);
  FileStatus status(const std::string& path) override;
  std::optional<std::string> canonical(const std::string& path) override;
  std::string read(const std::string& path, std::uint64_t maxBytes) override;

 private:
  std::map<std::string, FileStatus> statuses_;
  std::map<std::string, std::optional<std::string>> canonicals_;
  std::map<std::string, std::string> files_;
};

}  // namespace covariant
