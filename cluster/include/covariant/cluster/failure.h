#pragma once

// What an exception means for the user: the documented exit code and the line printed on stderr.
// main() reports every error through it, and a distributed run sends it from the rank that
// failed to rank 0, which prints it once.

#include <exception>
#include <stdexcept>
#include <string>

namespace covariant {

struct Failure {
  int code = 0;         // 2 bad input, 3 runtime failure, 130 interrupted
  std::string message;  // the whole stderr line, without the newline
};

Failure describeFailure(const std::exception_ptr& error);

// The failure as rank 0 prints it for another rank: "error: rank 2: ...".
Failure onRank(Failure failure, int rank);

// Thrown on every rank of a distributed run that stops because some rank failed: rank 0 prints
// the failure, the others print nothing; all exit with its code.
class ClusterStop : public std::runtime_error {
 public:
  explicit ClusterStop(Failure failure)
      : std::runtime_error(failure.message), failure_(std::move(failure)) {}
  const Failure& failure() const { return failure_; }

 private:
  Failure failure_;
};

}  // namespace covariant
