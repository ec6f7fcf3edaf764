// SPDX-License-Identifier: MIT
// BoundedQueue: many producers, one consumer, never blocks a producer (DESIGN.md §3).
#pragma once

#include <algorithm>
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
// The queue is bounded by item count and, when given a way to weigh items, by the bytes they
// hold: a camera frame weighs a thousand IMU samples, and memory is what runs out.
// Thread-safe.
template <typename T>
class BoundedQueue {
  public:
    using WeighFn = size_t (*)(const T&);

    explicit BoundedQueue(size_t capacity, size_t maxBytes = 0, WeighFn weigh = nullptr)
        : capacity_(capacity), maxBytes_(maxBytes), weigh_(weigh) {}

    // Returns false (and counts a drop) when the queue is full or closed.
    bool tryPush(T item) {
        const size_t weight = weigh_ ? weigh_(item) : 0;
        {
            std::lock_guard lock(mutex_);
            // An item heavier than the whole budget still goes into an empty queue: refusing
            // it would drop that topic forever.
            const bool overBudget = maxBytes_ > 0 && bytes_ + weight > maxBytes_ && !items_.empty();
            if (closed_ || items_.size() >= capacity_ || overBudget) {
                ++dropped_;
                return false;
            }
            items_.push_back({std::move(item), weight});
            bytes_ += weight;
            peakBytes_ = std::max(peakBytes_, bytes_);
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
        Entry entry = std::move(items_.front());
        items_.pop_front();
        bytes_ -= entry.weight;
        return std::move(entry.item);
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
    size_t maxBytes() const { return maxBytes_; }
    // Bytes held now, and the most ever held: what the user sizes the budget by.
    size_t bytes() const {
        std::lock_guard lock(mutex_);
        return bytes_;
    }
    size_t peakBytes() const {
        std::lock_guard lock(mutex_);
        return peakBytes_;
    }

  private:
    struct Entry {
        T item;
        size_t weight;
    };
    const size_t capacity_;
    const size_t maxBytes_;
    const WeighFn weigh_;
    mutable std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<Entry> items_;
    size_t bytes_ = 0;
    size_t peakBytes_ = 0;
    bool closed_ = false;
    uint64_t pushed_ = 0;
    uint64_t dropped_ = 0;
};

}  // namespace livgm::core
