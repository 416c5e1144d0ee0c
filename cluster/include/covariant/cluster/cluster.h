#pragma once

// This process's part in a run that mpirun started (docs/distributed.md). Without mpirun it is
// a cluster of one: nothing is loaded or started, and every call does what one process does.

#include <covariant/scenes/scene.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/scenes/scene_loader.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include <covariant/cluster/transport.h>

namespace covariant {

// Overrides the version a rank reports to the others: a test hook, to start a rank that claims
// to be another covariant.
inline constexpr const char* kReportedVersionVariable = "COVARIANT_TEST_REPORTED_VERSION";

class Cluster {
 public:
  // A cluster of one: every call does what one process does.
  Cluster() = default;
  // Under mpirun (OMPI_COMM_WORLD_SIZE or PMIX_RANK in the environment) loads the MPI module and
  // starts MPI; ResourceError when that fails. Once `cancel` is true (Ctrl-C), agree() stops
  // every rank.
  Cluster(int& argc, char**& argv, std::string version, const std::atomic<bool>* cancel = nullptr);
  // Every rank must run the same version (the tile messages have no other check); otherwise
  // every rank throws ClusterStop naming both versions.
  void checkVersions();
  ~Cluster();
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;
  bool started() const { return transport_ != nullptr; }  // MPI runs (even on one rank)
  bool distributed() const { return started() && transport_->size() > 1; }
  int rank() const { return transport_ ? transport_->rank() : 0; }
  int size() const { return transport_ ? transport_->size() : 1; }
  bool root() const { return rank() == 0; }
  Transport& transport() { return *transport_; }

  // Runs `step` on every rank (rootOnly: on rank 0 alone). If it fails, or the cancel flag rose,
  // on some rank, every rank throws ClusterStop with the failure of the lowest such rank.
  void agree(const std::function<void()>& step, bool rootOnly = false);

  // Rank 0 reads the scene and every file it names and sends their bytes to the other ranks,
  // which load from those bytes (file_source.h): no rank needs to see rank 0's files.
  // `options` as loadAnyScene takes them; only rank 0 prints the warnings.
  Scene loadScene(const std::string& path, const LoadLimits& limits,
                  const SceneFileOptions& options = {});

 private:
  void* module_ = nullptr;
  const std::atomic<bool>* cancel_ = nullptr;
  std::unique_ptr<Transport> transport_;
  std::string version_;
};

}  // namespace covariant
