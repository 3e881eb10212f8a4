// Typed, path-aware access to a parsed JSON document for the synth
// module's file readers (truth.json, cameras.json): a wrong or missing
// member throws SchemaError with its path ("objects[2].faces[0].normal"),
// which ParseJsonDocument turns into kInvalidData naming the source.
// Internal to core/synth's .cpp files (it includes nlohmann/json).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cerrno>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::synth::json {

using Json = nlohmann::ordered_json;
using Eigen::Vector3d;

struct SchemaError {
  std::string path;
  std::string what;
};

class Node {
 public:
  Node(const Json& j, std::string path) : j_(j), path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& what) const { throw SchemaError{path_, what}; }
  bool Has(const char* key) const { return j_.is_object() && j_.contains(key); }
  Node operator[](const char* key) const {
    if (!j_.is_object()) Fail("expected an object");
    if (!j_.contains(key)) throw SchemaError{Join(key), "missing"};
    return Node(j_.at(key), Join(key));
  }
  Node At(size_t i) const { return Node(j_.at(i), path_ + "[" + std::to_string(i) + "]"); }
  size_t Size() const {
    if (!j_.is_array()) Fail("expected an array");
    return j_.size();
  }
  double Number() const {
    if (!j_.is_number()) Fail("expected a number");
    return j_.get<double>();
  }
  int64_t Integer() const {
    if (!j_.is_number_integer()) Fail("expected an integer");
    return j_.get<int64_t>();
  }
  std::string String() const {
    if (!j_.is_string()) Fail("expected a string");
    return j_.get<std::string>();
  }
  bool Bool() const {
    if (!j_.is_boolean()) Fail("expected true or false");
    return j_.get<bool>();
  }
  Vector3d Vec3() const {
    if (!j_.is_array() || j_.size() != 3 || !j_[0].is_number() || !j_[1].is_number() || !j_[2].is_number()) {
      Fail("expected 3 numbers");
    }
    return {j_[0].get<double>(), j_[1].get<double>(), j_[2].get<double>()};
  }
  std::vector<Vector3d> Vec3s() const {
    std::vector<Vector3d> out;
    for (size_t i = 0; i < Size(); ++i) out.push_back(At(i).Vec3());
    return out;
  }
  template <size_t N>
  std::array<int, N> Ints() const {
    if (Size() != N) Fail("expected " + std::to_string(N) + " integers");
    std::array<int, N> out{};
    for (size_t i = 0; i < N; ++i) out[i] = static_cast<int>(At(i).Integer());
    return out;
  }

 private:
  std::string Join(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  const Json& j_;
  std::string path_;
};

// Parses `text` and hands the root to read(Node) -> T; syntax errors name
// the byte, schema errors the member path.
template <typename T, typename Read>
Result<T> ParseJsonDocument(std::string_view text, std::string_view source_name, Read&& read) {
  const std::string source(source_name);
  Json root;
  try {
    root = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // e.what() repeats the byte; keep nlohmann's reason after its prefix.
    std::string reason = e.what();
    if (const size_t colon = reason.find(": "); colon != std::string::npos) reason = reason.substr(colon + 2);
    return MakeError(ErrorCode::kInvalidData, source + ": byte " + std::to_string(e.byte) + ": " + reason);
  } catch (const Json::exception& e) {  // out_of_range: a number beyond double ("1e99999")
    return MakeError(ErrorCode::kInvalidData, source + ": " + e.what());
  }
  try {
    return read(Node(root, ""));
  } catch (const SchemaError& e) {
    return MakeError(ErrorCode::kInvalidData, source + ": " + (e.path.empty() ? "top level" : e.path) + ": " + e.what);
  } catch (const Json::exception& e) {
    return MakeError(ErrorCode::kInvalidData, source + ": " + e.what());
  }
}

// The whole file; kNotFound / kIoError naming it.
inline Result<std::string> ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const std::error_code ec(errno, std::generic_category());
    return MakeError(errno == ENOENT ? ErrorCode::kNotFound : ErrorCode::kIoError, path + ": " + ec.message());
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return MakeError(ErrorCode::kIoError, path + ": read failed");
  return text.str();
}

}  // namespace asbuilt::synth::json
