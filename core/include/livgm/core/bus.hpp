// SPDX-License-Identifier: MIT
// Bus: drivers publish messages, consumers (recorder, live mapping) subscribe with their own
// bounded queue, so one slow consumer never holds up a driver or another consumer.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "livgm/core/bounded_queue.hpp"
#include "livgm/core/messages.hpp"

namespace livgm::core {

using MessageQueue = BoundedQueue<Message>;

struct SubscriberCounters {
    std::string name;
    uint64_t delivered = 0;
    uint64_t dropped = 0;
    std::map<std::string, uint64_t> droppedByTopic;  // only topics that lost something
    size_t queuedBytes = 0;
    size_t peakQueuedBytes = 0;
    size_t maxQueuedBytes = 0;  // the budget; 0: bounded by count only
};

// Thread-safe. Subscribing while drivers publish is allowed; a subscriber sees the messages
// published after it subscribed.
class Bus {
  public:
    // `name` identifies the consumer in drop reports ("recorder", "lio"). The queue holds at
    // most `capacity` messages and, when maxBytes > 0, at most that many payload bytes.
    // `topics`: only these (empty: every topic).
    std::shared_ptr<MessageQueue> subscribe(std::string name, size_t capacity, size_t maxBytes = 0,
                                            std::vector<std::string> topics = {});

    // Hands the message to every subscriber's queue; full queues count a drop.
    void publish(const Message& message);

    // Closes every subscriber queue so consumers drain and finish.
    void close();

    uint64_t published() const;
    std::vector<SubscriberCounters> subscriberCounters() const;
    // How full the fullest subscriber queue is, 0..1, by count or by bytes: a source that can
    // go as fast as its consumers (a replay at rate 0) waits while this is high instead of
    // making them drop.
    double fullestQueue() const;

  private:
    struct Subscriber {
        std::string name;
        std::shared_ptr<MessageQueue> queue;
        std::vector<std::string> topics;
        std::map<std::string, uint64_t> droppedByTopic;
    };
    mutable std::mutex mutex_;
    std::vector<Subscriber> subscribers_;
    uint64_t published_ = 0;
};

}  // namespace livgm::core
