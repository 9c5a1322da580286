#pragma once
/// A value or an error message: how the core and config layers report failure (no exceptions). A function
/// that has nothing to return but can fail returns a Status.

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

namespace swarm::core {

/// An error carried by value. `message` is complete and meant for a human: it names the file,
/// the place in it, what is wrong and what is allowed.
struct Error {
    std::string message;
};

namespace detail {
/// Asking a failed result for its value is a bug of the caller: said, with the error it ignored, and ended.
[[noreturn]] inline void valueOfFailedResult(const std::string& error) {
    std::fprintf(stderr, "swarm: the value of a failed result was used; its error: %s\n", error.c_str());
    std::abort();
}
}  // namespace detail

template <typename T>
class [[nodiscard]] Result {
  public:
    Result(T value) : value_(std::move(value)) {}              // NOLINT(google-explicit-constructor)
    Result(Error error) : error_(std::move(error.message)) {}  // NOLINT(google-explicit-constructor)

    bool ok() const { return value_.has_value(); }
    explicit operator bool() const { return ok(); }
    const T& value() const& { return checked(), *value_; }
    T& value() & { return checked(), *value_; }
    T&& value() && { return checked(), std::move(*value_); }
    const std::string& error() const { return error_; }

  private:
    void checked() const {
        if (!value_) {
            detail::valueOfFailedResult(error_);
        }
    }
    std::optional<T> value_;
    std::string error_;
};

/// Done, or the error that stopped it.
template <>
class [[nodiscard]] Result<void> {
  public:
    Result() = default;  ///< done
    Result(Error error)
        : failed_(true), error_(std::move(error.message)) {}  // NOLINT(google-explicit-constructor)

    bool ok() const { return !failed_; }
    explicit operator bool() const { return ok(); }
    const std::string& error() const { return error_; }

  private:
    bool failed_ = false;
    std::string error_;
};
using Status = Result<void>;

}  // namespace swarm::core
