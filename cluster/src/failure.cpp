#include <covariant/cluster/failure.h>
#include <covariant/renderer/render_cancelled.h>

#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/renderer.h>
#include <covariant/util/input_error.h>

#include <new>

namespace covariant {

Failure describeFailure(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const ClusterStop& e) {
    return e.failure();
  } catch (const InputError& e) {
    return {2, std::string("error: ") + e.what()};
  } catch (const RenderCancelled&) {
    return {130, "interrupted: nothing was written"};  // 128 + SIGINT, as a shell reports it
  } catch (const ResourceError& e) {
    return {3, std::string("error: ") + e.what()};
  } catch (const EmbreeError& e) {
    return {3, std::string("error: ") + e.what()};
  } catch (const std::bad_alloc&) {
    return {3, "error: out of memory"};
  } catch (const std::exception& e) {
    return {3, std::string("error: ") + e.what()};
  }
}

Failure onRank(Failure failure, int rank) {
  const std::string prefix = "error: ";
  if (rank != 0 && failure.message.rfind(prefix, 0) == 0)
    failure.message.insert(prefix.size(), "rank " + std::to_string(rank) + ": ");
  return failure;
}

}  // namespace covariant
