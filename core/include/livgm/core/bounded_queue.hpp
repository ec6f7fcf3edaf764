// SPDX-License-Identifier: MIT
// BoundedQueue: many producers, one consumer, never blocks a producer (DESIGN.md §3).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace livgm::core {

// A full queue refuses the newest item and counts it: a driver's I/O thread must never wait on
// a slow consumer, and a drop that is counted is a drop the user can be told about.
// Thread-safe.
template <typename T>
class BoundedQueue {
  public:
    explicit BoundedQueue(size_t capacity) : capacity_(capacity) {}

    // Returns false (and counts a drop) when the queue is full or closed.
    bool tryPush(T item) {
        {
            std::lock_guard lock(mutex_);
            if (closed_ || items_.size() >= capacity_) {
                ++dropped_;
                return false;
            }
            items_.push_back(std::move(item));
            ++pushed_;
        }
        ready_.notify_one();
        return true;
    }

    // Waits up to `timeout` for an item. Empty when the wait ran out, or when the queue is
    // closed and drained.
    std::optional<T> pop(std::chrono::milliseconds timeout) {
        std::unique_lock lock(mutex_);
        ready_.wait_for(lock, timeout, [&] { return closed_ || !items_.empty(); });
        if (items_.empty()) return std::nullopt;
        T item = std::move(items_.front());
        items_.pop_front();
        return item;
    }

    // After close, pushes are refused and pop drains what is left, then returns empty at once.
    void close() {
        {
            std::lock_guard lock(mutex_);
            closed_ = true;
        }
        ready_.notify_all();
    }

    bool closedAndEmpty() const {
        std::lock_guard lock(mutex_);
        return closed_ && items_.empty();
    }
    uint64_t pushed() const {
        std::lock_guard lock(mutex_);
        return pushed_;
    }
    uint64_t dropped() const {
        std::lock_guard lock(mutex_);
        return dropped_;
    }
    size_t size() const {
        std::lock_guard lock(mutex_);
        return items_.size();
    }
    size_t capacity() const { return capacity_; }

  private:
    const size_t capacity_;
    mutable std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<T> items_;
    bool closed_ = false;
    uint64_t pushed_ = 0;
    uint64_t dropped_ = 0;
};

}  // namespace livgm::core
