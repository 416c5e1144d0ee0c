#include <covariant/renderer/versions.h>

#include <OpenImageIO/oiioversion.h>
#include <embree3/rtcore_config.h>

namespace covariant {

LibraryVersions libraryVersions() {
  return {COVARIANT_VERSION, RTC_VERSION_STRING, OIIO_VERSION_STRING};
}

}  // namespace covariant
