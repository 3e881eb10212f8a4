// The server's version (the project's, from CMake), as Health reports it.
#pragma once

#include <string_view>

namespace asbuilt::api {

// "MAJOR.MINOR.PATCH", e.g. "0.1.0".
std::string_view ServerVersion();

}  // namespace asbuilt::api
