// Names for extra fields in a file header: no blanks (they would split the
// header line) and no clash with another field of the same file.
#pragma once

#include <set>
#include <string>

namespace asbuilt::io {

class OutputNames {
 public:
  // Reserves a fixed name (x, y, z, ...) written by the format itself.
  void Reserve(const std::string& name) { used_.insert(name); }
  // `wanted` with blanks replaced by '_', suffixed _2, _3, ... when taken.
  std::string Unique(const std::string& wanted);

 private:
  std::set<std::string> used_;
};

// A text for a one-line header comment: line breaks become spaces.
std::string OneLine(std::string text);

}  // namespace asbuilt::io
