// Opens a file for one of the point-cloud readers with a read buffer no
// larger than the file: a 2 KB file does not cost a 4 MiB allocation (which
// dominates reading many small files, and fuzzing). A buffer at least as big
// as the file serves every Take() the readers make, since none asks for more
// than the bytes left.
#pragma once

#include <memory>
#include <string>

#include "core/io/base/file_reader.h"

namespace asbuilt::io {

Result<std::unique_ptr<FileReader>> OpenForReading(const std::string& path, Progress progress);

}  // namespace asbuilt::io
