// Typed errors and Result<T>: every core algorithm returns one of these
// instead of throwing, so the server can map failures to API status codes.
#pragma once

#include <cassert>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace asbuilt {

enum class ErrorCode {
  kInvalidArgument,    // a parameter is absurd (names the parameter)
  kAlreadyExists,      // an id or name that must be new is taken
  kFailedPrecondition, // the request is valid but not now / not for this input (wrong dataset kind)
  kResourceExhausted,  // a size limit or quota
  kUnauthenticated,    // missing or bad credentials
  kPermissionDenied,   // credentials fine, not allowed
  kInvalidData,        // input data is malformed (bad file, NaN, too few points)
  kUnsupportedFormat,  // recognised but not supported (LAZ, E57, ...)
  kNotFound,           // a file or entity does not exist
  kIoError,            // the OS refused a read or write (disk full, permissions)
  kDegenerate,         // input is valid but geometrically degenerate (collinear, one plane)
  kCancelled,          // the progress callback asked to stop
  kInternal,           // a bug: an invariant did not hold
};

std::string_view ErrorCodeName(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;  // human-readable, complete: names the file/field and the reason

  // "invalid_data: scan.ply: byte 812: ..." for logs and CLI output.
  std::string ToString() const;
};

inline Error MakeError(ErrorCode code, std::string message) {
  return Error{code, std::move(message)};
}

// A value or an Error. Small on purpose: no exceptions cross module borders.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}        // NOLINT(google-explicit-constructor)
  Result(Error error) : data_(std::move(error)) {}    // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(data_); }
  explicit operator bool() const { return ok(); }

  T& value() & { assert(ok()); return std::get<T>(data_); }
  const T& value() const& { assert(ok()); return std::get<T>(data_); }
  T&& value() && { assert(ok()); return std::get<T>(std::move(data_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { assert(!ok()); return std::get<Error>(data_); }

 private:
  std::variant<T, Error> data_;
};

// Result for operations without a value.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT(google-explicit-constructor)
  static Status Ok() { return Status(); }

  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const { assert(!ok_); return error_; }

 private:
  Error error_;
  bool ok_ = true;
};

}  // namespace asbuilt
