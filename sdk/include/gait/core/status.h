// Status and Result<T>: how every fallible Gait call reports failure.
// No exceptions cross the public boundary (docs/contributing.md).
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace gait {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  // a documented precondition does not hold
  kNotFound,         // a file, clip, joint or sample that does not exist
  kParseError,       // malformed text or binary input (message names where)
  kUnsupported,      // valid input that Gait cannot handle (message says why)
  kIoError,          // the OS refused a read or write
  kCorrupt,          // a binary asset failed its tag, version, size or hash
  kOutOfRange,       // a number outside its documented limits
  kInternal,         // a bug in Gait; please report it
};

const char* status_code_name(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message)
      : code_(code), message_(std::move(message)) {}

  static Status Ok() { return {}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "ParseError: file.bvh:12: expected a number, got 'abc'".
  std::string to_string() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// A value or the Status that explains why there is none.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  Result(Status status) : status_(std::move(status)) {}  // NOLINT

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() { return *value_; }
  const T& operator*() const { return *value_; }

 private:
  std::optional<T> value_;
  Status status_{StatusCode::kInternal, "empty Result"};
};

}  // namespace gait

#define GAIT_RETURN_IF_ERROR(expr)          \
  do {                                      \
    ::gait::Status gait_status_ = (expr);   \
    if (!gait_status_.ok()) return gait_status_; \
  } while (0)
