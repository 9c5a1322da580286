#pragma once
/// A value or an error message: how the core and config layers report failure (no exceptions).

#include <optional>
#include <string>
#include <utility>

namespace swarm::core {

/// An error carried by value. `message` is complete and meant for a human: it names the file,
/// the place in it, what is wrong and what is allowed.
struct Error {
    std::string message;
};

template <typename T>
class Result {
  public:
    Result(T value) : value_(std::move(value)) {}              // NOLINT(google-explicit-constructor)
    Result(Error error) : error_(std::move(error.message)) {}  // NOLINT(google-explicit-constructor)

    bool ok() const { return value_.has_value(); }
    explicit operator bool() const { return ok(); }
    const T& value() const& { return *value_; }
    T& value() & { return *value_; }
    T&& value() && { return std::move(*value_); }
    const std::string& error() const { return error_; }

  private:
    std::optional<T> value_;
    std::string error_;
};

}  // namespace swarm::core
