// Where the server keeps its state when --data-dir is not given, and making
// sure that folder exists and is ours before anything is written there.
#pragma once

#include <filesystem>

#include "core/common/error.h"

namespace asbuilt::daemon {

// $XDG_DATA_HOME/asbuilt (when set and absolute), else $HOME/.local/share/asbuilt;
// kNotFound naming --data-dir when neither variable helps.
Result<std::filesystem::path> DefaultDataDir();

// Creates `dir` (and its parents) when missing, the last level owner-only
// (0700: datasets are the client's data). kIoError naming the path when it
// cannot be created, is not a directory or is not writable.
Status PrepareDataDir(const std::filesystem::path& dir);

}  // namespace asbuilt::daemon
