#include "server/api/version.h"

#ifndef ASBUILT_VERSION
#error "ASBUILT_VERSION must be defined by the build (server/api/CMakeLists.txt)"
#endif

namespace asbuilt::api {

std::string_view ServerVersion() { return ASBUILT_VERSION; }

}  // namespace asbuilt::api
