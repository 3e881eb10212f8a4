// A georeferenced box room (floor and four walls, 10 m x 10 m x 3 m, at
// x = 500000, y = 4000000) of about n points, as a file in the format its
// extension names; for server tests and the load benchmark.
#pragma once

#include <cstddef>
#include <string>

namespace asbuilt::testing {

// 5 faces of floor(sqrt(n / 5))^2 points each; false when the file cannot be written.
bool WriteRoomCloud(const std::string& path, size_t n);

}  // namespace asbuilt::testing
