// SPDX-License-Identifier: MIT
// Status and Result<T>: how every module reports failure without exceptions (DESIGN.md §8).
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace livgm::core {

enum class StatusCode {
    Ok,
    InvalidInput,  // the user's input is wrong: a file, an argument, a packet
    NotFound,      // a file, device or key that should be there is not
    IoError,       // the operating system refused: open, read, write, socket
    Corrupt,       // data fails its own checks: CRC, magic, lengths
    Truncated,     // data ends before it should
    Unavailable,   // a device or peer is not answering (yet)
    Internal,      // a broken invariant of ours
};

const char* toString(StatusCode code);

// A failure carries a message that tells the user what is wrong and what to do about it.
class [[nodiscard]] Status {
  public:
    Status() = default;
    Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
    static Status ok() { return {}; }

    bool isOk() const { return code_ == StatusCode::Ok; }
    StatusCode code() const { return code_; }
    const std::string& message() const { return message_; }

  private:
    StatusCode code_ = StatusCode::Ok;
    std::string message_;
};

// Either a value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
  public:
    Result(T value) : state_(std::move(value)) {}
    Result(Status status) : state_(std::move(status)) {
        assert(!std::get<Status>(state_).isOk() &&
               "a Result built from a Status must be a failure");
    }

    bool isOk() const { return std::holds_alternative<T>(state_); }
    const Status& status() const {
        static const Status kOk;
        return isOk() ? kOk : std::get<Status>(state_);
    }
    T& value() & { return std::get<T>(state_); }
    const T& value() const& { return std::get<T>(state_); }
    T&& value() && { return std::get<T>(std::move(state_)); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }

  private:
    std::variant<T, Status> state_;
};

}  // namespace livgm::core
