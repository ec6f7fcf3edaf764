// SPDX-License-Identifier: MIT
// Recorder: drains its bus subscription into an MCAP log with ROS 2 schemas, on its own thread.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "livgm/core/bus.hpp"
#include "livgm/core/status.hpp"
#include "livgm/recorder/log_writer.hpp"

namespace livgm::recorder {

struct RecorderOptions {
    std::string path;  // the .mcap file to create; it must not exist
    McapWriterOptions mcap;
    // A chunk still open after this long is written anyway: it bounds what a crash can lose.
    core::Duration maxChunkAge = std::chrono::seconds(1);
};

struct RecorderCounters {
    uint64_t messagesWritten = 0;
    uint64_t messagesLost = 0;  // taken from the queue but not written (after a write error)
    uint64_t fileBytes = 0;
    std::map<std::string, TopicCounters> topics;
};

// Thread-safe: counters() may be called from any thread while it runs.
class Recorder {
  public:
    static core::Result<std::unique_ptr<Recorder>> open(const RecorderOptions& options,
                                                        std::shared_ptr<core::MessageQueue> queue);
    ~Recorder();

    void start();
    // Waits until the queue is closed and drained, then closes the file. Returns the first
    // write error, if there was one.
    core::Status finish();

    RecorderCounters counters() const;

  private:
    Recorder(RecorderOptions options, std::shared_ptr<core::MessageQueue> queue);
    void run();
    core::Status writeOne(const core::Message& message);

    RecorderOptions options_;
    std::shared_ptr<core::MessageQueue> queue_;
    LogWriter writer_;
    std::thread thread_;

    mutable std::mutex mutex_;
    RecorderCounters counters_;
    core::Status error_;
};

}  // namespace livgm::recorder
