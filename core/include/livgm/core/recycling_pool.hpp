// SPDX-License-Identifier: MIT
// RecyclingPool: hands out shared, mutable-until-published objects whose storage comes back to
// the pool when the last consumer lets go. Big per-message buffers (a scan is ~600 kB, a frame
// 1.3 MB) would otherwise be fresh pages every time, and first-touch page faults then cost
// more than the work itself.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace livgm::core {

// Thread-safe: objects may be released on any thread, also after the pool is gone.
template <typename T>
class RecyclingPool {
public:
    // `reset` readies a recycled object for reuse (e.g. clear a vector, keeping its capacity).
    RecyclingPool(size_t keep, std::function<void(T&)> reset)
        : state_(std::make_shared<State>()), keep_(keep), reset_(std::move(reset)) {}

    std::shared_ptr<T> acquire() {
        std::unique_ptr<T> object;
        {
            std::lock_guard lock(state_->mutex);
            if (!state_->free.empty()) {
                object = std::move(state_->free.back());
                state_->free.pop_back();
            }
        }
        if (object) reset_(*object);
        else object = std::make_unique<T>();
        std::weak_ptr<State> home = state_;
        const size_t keep = keep_;
        return std::shared_ptr<T>(object.release(), [home, keep](T* released) {
            std::unique_ptr<T> owned(released);
            if (auto state = home.lock()) {
                std::lock_guard lock(state->mutex);
                if (state->free.size() < keep) state->free.push_back(std::move(owned));
            }
        });
    }

private:
    struct State {
        std::mutex mutex;
        std::vector<std::unique_ptr<T>> free;
    };
    std::shared_ptr<State> state_;
    size_t keep_;
    std::function<void(T&)> reset_;
};

}  // namespace livgm::core
