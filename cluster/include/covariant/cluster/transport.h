#pragma once

// The few MPI operations a distributed run needs, behind an interface: the implementation
// (mpi_transport.cpp) is a module loaded only when mpirun started the process, so that a plain
// run neither links nor starts Open MPI (docs/distributed.md).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace covariant {

class Transport {
 public:
  struct Message {
    int source = -1;
    int tag = 0;
    std::string bytes;
  };
  virtual ~Transport() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Collectives: every rank calls them in the same order, from the thread that started MPI.
  // They wait by polling with short sleeps, so that a rank waiting leaves its cores to others.
  virtual void broadcast(std::string& bytes, int root) = 0;
  virtual int minimum(int value) = 0;
  // Every rank's bytes, in rank order, on rank 0; empty elsewhere.
  virtual std::vector<std::string> gather(const std::string& bytes) = 0;
  // Point to point, never blocking: post() sends in the background, receive() returns a message
  // that has arrived, if any, and progress() is true while some posted send is incomplete.
  virtual void post(int destination, int tag, std::string bytes) = 0;
  virtual std::optional<Message> receive() = 0;
  virtual bool progress() = 0;
  virtual std::uint64_t bytesSent() const = 0;
  virtual void finish() = 0;  // MPI_Finalize
};

}  // namespace covariant

// The module's one entry point. Null with a message in `error` when MPI cannot start.
extern "C" covariant::Transport* covariantStartMpi(int* argc, char*** argv, char* error,
                                                   unsigned long errorSize);
