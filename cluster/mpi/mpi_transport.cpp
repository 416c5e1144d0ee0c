// The Open MPI side of a distributed run, built as the module covariant_mpi (see
// mpi_transport.h). MPI is started with MPI_THREAD_FUNNELED: only the main thread calls it.

#include <covariant/cluster/transport.h>

#include <mpi.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <list>
#include <thread>

namespace covariant {

namespace {

// Waiting ranks sleep this long between tests instead of spinning in MPI_Wait.
constexpr auto kPollInterval = std::chrono::microseconds(200);
// MPI counts are int: large broadcasts go in pieces of this size.
constexpr std::size_t kPieceBytes = std::size_t{1} << 30;

void waitQuietly(MPI_Request& request) {
  int done = 0;
  MPI_Test(&request, &done, MPI_STATUS_IGNORE);
  while (!done) {
    std::this_thread::sleep_for(kPollInterval);
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
  }
}

class MpiTransport final : public Transport {
 public:
  MpiTransport() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void broadcast(std::string& bytes, int root) override {
    unsigned long long size = bytes.size();
    MPI_Request request;
    MPI_Ibcast(&size, 1, MPI_UNSIGNED_LONG_LONG, root, MPI_COMM_WORLD, &request);
    waitQuietly(request);
    if (rank_ != root) bytes.resize(static_cast<std::size_t>(size));
    for (std::size_t offset = 0; offset < bytes.size(); offset += kPieceBytes) {
      const int count = static_cast<int>(std::min(kPieceBytes, bytes.size() - offset));
      MPI_Ibcast(bytes.data() + offset, count, MPI_BYTE, root, MPI_COMM_WORLD, &request);
      waitQuietly(request);
    }
    if (rank_ == root) sent_ += static_cast<std::uint64_t>(bytes.size()) * (size_ - 1);
  }

  int minimum(int value) override {
    int result = 0;
    MPI_Request request;
    MPI_Iallreduce(&value, &result, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &request);
    waitQuietly(request);
    return result;
  }

  std::vector<std::string> gather(const std::string& bytes) override {
    int size = static_cast<int>(bytes.size());
    std::vector<int> sizes(rank_ == 0 ? size_ : 0), offsets(sizes.size());
    MPI_Request request;
    MPI_Igather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD, &request);
    waitQuietly(request);
    std::string all;
    for (std::size_t r = 0; r < sizes.size(); ++r) {
      offsets[r] = static_cast<int>(all.size());
      all.resize(all.size() + static_cast<std::size_t>(sizes[r]));
    }
    MPI_Igatherv(bytes.data(), size, MPI_BYTE, all.data(), sizes.data(), offsets.data(), MPI_BYTE,
                 0, MPI_COMM_WORLD, &request);
    waitQuietly(request);
    if (rank_ != 0) sent_ += bytes.size();
    std::vector<std::string> result;
    for (std::size_t r = 0; r < sizes.size(); ++r)
      result.push_back(
          all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r])));
    return result;
  }

  void post(int destination, int tag, std::string bytes) override {
    sent_ += bytes.size();
    pending_.push_back(Pending{std::move(bytes), MPI_REQUEST_NULL});
    Pending& send = pending_.back();
    MPI_Isend(send.bytes.data(), static_cast<int>(send.bytes.size()), MPI_BYTE, destination, tag,
              MPI_COMM_WORLD, &send.request);
  }

  std::optional<Message> receive() override {
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
    if (!arrived) return std::nullopt;
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    Message message;
    message.source = status.MPI_SOURCE;
    message.tag = status.MPI_TAG;
    message.bytes.resize(static_cast<std::size_t>(count));
    MPI_Recv(message.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG,
             MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return message;
  }

  bool progress() override {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? pending_.erase(it) : std::next(it);
    }
    return !pending_.empty();
  }

  std::uint64_t bytesSent() const override { return sent_; }

  void finish() override { MPI_Finalize(); }

 private:
  struct Pending {
    std::string bytes;  // kept alive until the send completes
    MPI_Request request;
  };
  int rank_ = 0, size_ = 1;
  std::list<Pending> pending_;
  std::uint64_t sent_ = 0;
};

}  // namespace

}  // namespace covariant

extern "C" covariant::Transport* covariantStartMpi(int* argc, char*** argv, char* error,
                                                   unsigned long errorSize) {
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    std::snprintf(error, errorSize, "MPI_Init_thread failed");
    return nullptr;
  }
  if (provided < MPI_THREAD_FUNNELED) {
    std::snprintf(error, errorSize, "this MPI cannot be used from a threaded program");
    MPI_Finalize();
    return nullptr;
  }
  return new covariant::MpiTransport();
}
