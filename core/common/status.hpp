// SPDX-License-Identifier: Apache-2.0
// Status and Result<T>: errors as values at the core's boundary (STYLE 2.5).
// Codes copy gRPC's canonical set so that the server maps them one to one.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace ldem {

enum class StatusCode {
  kOk = 0,
  kCancelled = 1,
  kInvalidArgument = 3,
  kNotFound = 5,
  kResourceExhausted = 8,
  kFailedPrecondition = 9,
  kInternal = 13,
  kUnavailable = 14,
  kDataLoss = 15,
};

/// One problem with one input field: `field` is a path such as
/// `domain.cell_size` or `outputs.probes[2].point`.
struct FieldViolation {
  std::string field;
  std::string reason;
};

/// The outcome of an operation that can fail for reasons a user or the
/// environment causes. An ok Status carries nothing else.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message, std::string reason = {},
         std::vector<FieldViolation> violations = {})
      : code_(code),
        message_(std::move(message)),
        reason_(std::move(reason)),
        violations_(std::move(violations)) {}

  static Status invalid_argument(std::vector<FieldViolation> violations);

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  /// A stable upper-case token (e.g. NUMERICAL_INSTABILITY), empty if none.
  const std::string& reason() const { return reason_; }
  const std::vector<FieldViolation>& violations() const { return violations_; }

  /// The message followed by one line per field violation.
  std::string to_string() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
  std::string reason_;
  std::vector<FieldViolation> violations_;
};

const char* status_code_name(StatusCode code);

/// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}          // NOLINT(google-explicit-constructor)
  Result(Status status) : status_(std::move(status)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace ldem

/// Returns the Status of `expr` from the enclosing function unless it is ok.
#define LDEM_RETURN_IF_ERROR(expr)               \
  do {                                           \
    ::ldem::Status ldem_status_ = (expr);        \
    if (!ldem_status_.ok()) return ldem_status_; \
  } while (false)
