#include <covariant/util/file_source.h>
#include <covariant/util/format_bytes.h>

#include <covariant/util/input_error.h>
#include <covariant/util/input_file.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace covariant {

namespace {

namespace fs = std::filesystem;

void refuseOverCap(const std::string& path, std::uint64_t size, std::uint64_t maxBytes) {
  if (size > maxBytes)
    throw ResourceError(path + ": the file is " + formatBytes(size) + ", more than the " +
                        formatBytes(maxBytes) + " that can be read here");
}

class LocalFiles final : public FileSource {
 public:
  FileStatus status(const std::string& path) override {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    FileStatus result;
    result.exists = fs::exists(status);
    result.regular = fs::is_regular_file(status);
    result.directory = fs::is_directory(status);
    if (result.regular) {
      const std::uintmax_t size = fs::file_size(path, ec);
      if (!ec) result.size = size;
    }
    return result;
  }

  std::optional<std::string> canonical(const std::string& path) override {
    std::error_code ec;
    const fs::path absolute = fs::absolute(path, ec);
    if (ec) return std::nullopt;
    const fs::path resolved = fs::weakly_canonical(absolute, ec);
    if (ec) return std::nullopt;
    return resolved.string();
  }

  std::string read(const std::string& path, std::uint64_t maxBytes) override {
    const FileStatus status = this->status(path);
    if (!status.exists) throw InputError(path, "no such file");
    if (status.directory) throw InputError(path, "is a folder, not a file");
    if (status.size) refuseOverCap(path, *status.size, maxBytes);
    const std::uint64_t cap = status.regular ? maxBytes : std::min(maxBytes, kMaxStreamInputBytes);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, std::string("cannot be opened: ") + std::strerror(errno));
    std::string bytes;
    char chunk[1 << 16];
    while (in) {
      in.read(chunk, sizeof chunk);
      const std::streamsize got = in.gcount();
      if (got <= 0) break;
      if (bytes.size() + static_cast<std::uint64_t>(got) > cap)
        throw ResourceError(path + ": holds more than " + formatBytes(cap) +
                            (status.regular
                                 ? std::string(" (it grew while being read)")
                                 : std::string(", the most read from a pipe or device")));
      bytes.append(chunk, static_cast<std::size_t>(got));
    }
    if (in.bad()) throw InputError(path, std::string("read failed: ") + std::strerror(errno));
    return bytes;
  }
};

FileSource* current = nullptr;

// The recording's wire format: a header line, then records of a kind letter, a length-prefixed
// path and the answer. Integers are 8 bytes, little-endian.
constexpr char kMagic[] = "covariant recorded files 1\n";

void putU64(std::string& out, std::uint64_t value) {
  for (int k = 0; k < 8; ++k) out += static_cast<char>((value >> (8 * k)) & 0xFF);
}

void putString(std::string& out, const std::string& text) {
  putU64(out, text.size());
  out += text;
}

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  bool atEnd() const { return offset_ == bytes_.size(); }
  std::uint64_t u64() {
    need(8);
    std::uint64_t value = 0;
    for (int k = 7; k >= 0; --k)
      value =
          value << 8 | static_cast<unsigned char>(bytes_[offset_ + static_cast<std::size_t>(k)]);
    offset_ += 8;
    return value;
  }
  char letter() {
    need(1);
    return bytes_[offset_++];
  }
  std::string string() {
    const std::uint64_t size = u64();
    need(size);
    std::string text = bytes_.substr(offset_, static_cast<std::size_t>(size));
    offset_ += static_cast<std::size_t>(size);
    return text;
  }
  void expect(const std::string& text) {
    need(text.size());
    if (bytes_.compare(offset_, text.size(), text) != 0) fail("not a recording of files");
    offset_ += text.size();
  }
  [[noreturn]] static void fail(const std::string& message) {
    throw InputError("recorded files", message);
  }

 private:
  void need(std::uint64_t count) const {
    if (count > bytes_.size() - offset_) fail("truncated");
  }
  const std::string& bytes_;
  std::size_t offset_ = 0;
};

}  // namespace

FileSource& localFiles() {
  static LocalFiles files;
  return files;
}

FileSource& fileSource() {
  return current ? *current : localFiles();
}

ScopedFileSource::ScopedFileSource(FileSource& source) : previous_(current) {
  current = &source;
}

ScopedFileSource::~ScopedFileSource() {
  current = previous_;
}

FileStatus RecordingFileSource::status(const std::string& path) {
  FileStatus answer = inner_.status(path);
  const std::lock_guard<std::mutex> lock(mutex_);
  statuses_[path] = answer;
  return answer;
}

std::optional<std::string> RecordingFileSource::canonical(const std::string& path) {
  std::optional<std::string> answer = inner_.canonical(path);
  const std::lock_guard<std::mutex> lock(mutex_);
  canonicals_[path] = answer;
  return answer;
}

std::string RecordingFileSource::read(const std::string& path, std::uint64_t maxBytes) {
  std::string bytes = inner_.read(path, maxBytes);
  const std::lock_guard<std::mutex> lock(mutex_);
  files_[path] = bytes;
  return bytes;
}

std::string RecordingFileSource::serialize() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::string out = kMagic;
  for (const auto& [path, status] : statuses_) {
    out += 'S';
    putString(out, path);
    out += static_cast<char>((status.exists ? 1 : 0) | (status.regular ? 2 : 0) |
                             (status.directory ? 4 : 0) | (status.size ? 8 : 0));
    putU64(out, status.size.value_or(0));
  }
  for (const auto& [path, canonical] : canonicals_) {
    out += canonical ? 'C' : 'c';
    putString(out, path);
    if (canonical) putString(out, *canonical);
  }
  for (const auto& [path, bytes] : files_) {
    out += 'R';
    putString(out, path);
    putString(out, bytes);
  }
  return out;
}

ReplayFileSource::ReplayFileSource(const std::string& serialized) {
  Reader in(serialized);
  in.expect(kMagic);
  while (!in.atEnd()) {
    const char kind = in.letter();
    std::string path = in.string();
    if (kind == 'S') {
      const char flags = in.letter();
      FileStatus status;
      status.exists = flags & 1;
      status.regular = flags & 2;
      status.directory = flags & 4;
      const std::uint64_t size = in.u64();
      if (flags & 8) status.size = size;
      statuses_[std::move(path)] = status;
    } else if (kind == 'C') {
      canonicals_[std::move(path)] = in.string();
    } else if (kind == 'c') {
      canonicals_[std::move(path)] = std::nullopt;
    } else if (kind == 'R') {
      files_[std::move(path)] = in.string();
    } else {
      Reader::fail("unknown record kind");
    }
  }
}

FileStatus ReplayFileSource::status(const std::string& path) {
  const auto it = statuses_.find(path);
  return it == statuses_.end() ? FileStatus{} : it->second;
}

std::optional<std::string> ReplayFileSource::canonical(const std::string& path) {
  const auto it = canonicals_.find(path);
  return it == canonicals_.end() ? std::nullopt : it->second;
}

std::string ReplayFileSource::read(const std::string& path, std::uint64_t maxBytes) {
  const auto it = files_.find(path);
  if (it == files_.end()) throw InputError(path, "no such file");
  refuseOverCap(path, it->second.size(), maxBytes);
  return it->second;
}

}  // namespace covariant
