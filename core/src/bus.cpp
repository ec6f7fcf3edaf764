// SPDX-License-Identifier: MIT
#include "livgm/core/bus.hpp"

#include <algorithm>

namespace livgm::core {

std::shared_ptr<MessageQueue> Bus::subscribe(std::string name, size_t capacity, size_t maxBytes,
                                             std::vector<std::string> topics) {
    auto queue = std::make_shared<MessageQueue>(capacity, maxBytes, &payloadBytes);
    std::lock_guard lock(mutex_);
    subscribers_.push_back({std::move(name), queue, std::move(topics), {}});
    return queue;
}

void Bus::publish(const Message& message) {
    // The lock only guards the subscriber list; tryPush never waits on a consumer.
    std::lock_guard lock(mutex_);
    ++published_;
    for (auto& subscriber : subscribers_) {
        const auto& topics = subscriber.topics;
        if (!topics.empty() && std::find(topics.begin(), topics.end(), message.topic) == topics.end()) continue;
        if (!subscriber.queue->tryPush(message)) ++subscriber.droppedByTopic[message.topic];
    }
}

void Bus::close() {
    std::lock_guard lock(mutex_);
    for (auto& subscriber : subscribers_) subscriber.queue->close();
}

uint64_t Bus::published() const {
    std::lock_guard lock(mutex_);
    return published_;
}

std::vector<SubscriberCounters> Bus::subscriberCounters() const {
    std::lock_guard lock(mutex_);
    std::vector<SubscriberCounters> counters;
    for (const auto& s : subscribers_) {
        counters.push_back({s.name, s.queue->pushed(), s.queue->dropped(), s.droppedByTopic,
                            s.queue->bytes(), s.queue->peakBytes(), s.queue->maxBytes()});
    }
    return counters;
}

double Bus::fullestQueue() const {
    std::lock_guard lock(mutex_);
    double fullest = 0;
    for (const auto& s : subscribers_) {
        const auto& q = *s.queue;
        fullest = std::max(fullest, double(q.size()) / double(q.capacity()));
        if (q.maxBytes() > 0) fullest = std::max(fullest, double(q.bytes()) / double(q.maxBytes()));
    }
    return fullest;
}

}  // namespace livgm::core
