#include <covariant/cluster/cluster.h>
#include <covariant/renderer/render_cancelled.h>

#include <covariant/renderer/renderer.h>
#include <covariant/scenes/scene_file.h>
#include <covariant/util/file_source.h>
#include <covariant/util/input_error.h>

#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>
#include <cstdlib>
#include <filesystem>

#include <covariant/cluster/failure.h>

namespace covariant {

namespace {

bool launchedByMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
}

// The module next to the executable (build tree) or where `make install` puts it.
std::string modulePath() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path folder = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const fs::path& candidate :
       {folder / COVARIANT_MPI_MODULE_NAME, folder / COVARIANT_MPI_MODULE_FROM_BINDIR})
    if (fs::exists(candidate, ec)) return candidate.string();
  return (folder / COVARIANT_MPI_MODULE_FROM_BINDIR).string();
}

}  // namespace

Cluster::Cluster(int& argc, char**& argv, std::string version, const std::atomic<bool>* cancel)
    : cancel_(cancel), version_(std::move(version)) {
  if (!launchedByMpirun()) return;
  const std::string path = modulePath();
  // Global: Open MPI's own plugins resolve their symbols against libmpi.
  module_ = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!module_)
    throw ResourceError("started by mpirun, but the MPI module cannot be loaded: " +
                        std::string(dlerror()));
  using Start = Transport* (*)(int*, char***, char*, unsigned long);
  const auto start = reinterpret_cast<Start>(dlsym(module_, "covariantStartMpi"));
  if (!start) throw ResourceError(path + ": not the covariant MPI module");
  char error[256] = "";
  transport_.reset(start(&argc, &argv, error, sizeof error));
  if (!transport_) throw ResourceError(std::string("MPI did not start: ") + error);
  if (!root()) {  // only rank 0 prints results; errors reach it through agree()
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, STDOUT_FILENO), close(null);
  }
}

Cluster::~Cluster() {
  if (transport_) transport_->finish();
  transport_.reset();
  // The module stays loaded: Open MPI's atexit handlers live in it.
}

void Cluster::checkVersions() {
  if (!distributed()) return;
  const char* override = std::getenv(kReportedVersionVariable);
  const std::string mine = override ? override : version_;
  const std::vector<std::string> versions = transport_->gather(mine);
  agree(
      [&] {
        for (std::size_t r = 1; r < versions.size(); ++r)
          if (versions[r] != versions[0])
            throw InputError("mpirun", "rank " + std::to_string(r) + " runs covariant " +
                                           versions[r] + " but rank 0 runs covariant " +
                                           versions[0] + ": every rank must run the same version");
      },
      true);
}

void Cluster::agree(const std::function<void()>& step, bool rootOnly) {
  if (!distributed()) {
    step();
    return;
  }
  Failure mine;
  try {
    if (!rootOnly || root()) step();
  } catch (...) {
    mine = onRank(describeFailure(std::current_exception()), rank());
  }
  if (mine.code == 0 && cancel_ && cancel_->load())
    mine = describeFailure(std::make_exception_ptr(RenderCancelled()));
  const int first = transport_->minimum(mine.code != 0 ? rank() : size());
  if (first == size()) return;
  std::string text = std::to_string(mine.code) + " " + mine.message;
  transport_->broadcast(text, first);
  const std::size_t space = text.find(' ');
  throw ClusterStop(Failure{std::atoi(text.c_str()), text.substr(space + 1)});
}

Scene Cluster::loadScene(const std::string& path, const LoadLimits& limits,
                         const SceneFileOptions& options) {
  if (!distributed()) return loadAnyScene(path, limits, options);
  Scene scene;
  std::string files;
  agree(
      [&] {
        RecordingFileSource recording(localFiles());
        const ScopedFileSource scope(recording);
        scene = loadAnyScene(path, limits, options);
        files = recording.serialize();
      },
      true);
  transport_->broadcast(files, 0);
  agree([&] {
    if (root()) return;
    ReplayFileSource replay(files);
    const ScopedFileSource scope(replay);
    scene = loadAnyScene(path, limits, {options.gltfScene, nullptr});
  });
  return scene;
}

}  // namespace covariant
