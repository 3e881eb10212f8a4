#include "core/io/base/output_names.h"

#include <cctype>

namespace asbuilt::io {

std::string OutputNames::Unique(const std::string& wanted) {
  std::string base = wanted.empty() ? std::string("field") : wanted;
  for (char& c : base) {
    if (std::isspace(static_cast<unsigned char>(c)) || !std::isprint(static_cast<unsigned char>(c))) c = '_';
  }
  std::string name = base;
  for (int k = 2; used_.count(name) != 0; ++k) name = base + "_" + std::to_string(k);
  used_.insert(name);
  return name;
}

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

}  // namespace asbuilt::io
