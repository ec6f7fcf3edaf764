// SPDX-License-Identifier: MIT
// Recorder: drains its bus subscription into MCAP logs with ROS 2 schemas, on its own thread.
// It splits files by size and duration, watches the free disk space, and when the disk fails
// it stops cleanly: the files on disk stay valid and the reason is kept for the user.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "livgm/core/bus.hpp"
#include "livgm/core/status.hpp"
#include "livgm/recorder/log_writer.hpp"
#include "livgm/recorder/output_file.hpp"

namespace livgm::recorder {

// The bytes an unprivileged writer may still put on the filesystem that holds `directory`.
core::Result<uint64_t> freeDiskBytes(const std::string& directory);

using OpenLogFile = std::function<core::Result<std::unique_ptr<OutputFile>>(const std::string&)>;

struct RecorderOptions {
    std::string directory;  // the session folder; files are log_000.mcap, log_001.mcap, ...
    McapWriterOptions mcap;
    std::vector<MetadataRecord> metadata;  // written into every file
    // A chunk still open after this long is written anyway: with chunks written as soon as they
    // are compressed, it bounds what a crash can lose (bench/kill_loss.sh measures the bound).
    core::Duration maxChunkAge = std::chrono::milliseconds(250);
    // Split: a new file once the current one holds this many bytes or spans this long (by
    // receive time). 0: no limit.
    uint64_t maxFileBytes = 0;
    core::Duration maxFileDuration{0};
    // Recording stops, cleanly, when the disk has less than this left.
    uint64_t minFreeBytes = 0;
    // How a file is created; the default makes a new POSIX file. Tests put faulty disks here.
    OpenLogFile openFile;
    // Messages the queue in front of the recorder refused, per topic (the bus counts them).
    // Each file ends with them in a "drops" Metadata record, so the log itself says what it
    // is missing.
    std::function<std::map<std::string, uint64_t>()> queueDrops;
};

struct RecorderCounters {
    uint64_t messagesWritten = 0;
    uint64_t messagesLost = 0;       // taken from the queue but never on disk (after a stop)
    uint64_t fileBytes = 0;          // over every file
    uint64_t freeBytes = 0;          // left on the session's filesystem at the last check
    std::vector<std::string> files;  // names inside the session folder, in order
    std::map<std::string, TopicCounters> topics;
};

// Thread-safe: counters(), stopReason() and stalledFor() may be called from any thread.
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
    // Empty while recording; why it stopped writing otherwise (disk full, free-space guard,
    // write error). It keeps draining its queue after a stop so drivers never back up.
    std::string stopReason() const;
    // How long the writer thread has gone without finishing a loop: a hung disk shows here.
    core::Duration stalledFor() const;

  private:
    Recorder(RecorderOptions options, std::shared_ptr<core::MessageQueue> queue);
    void run();
    core::Status writeOne(const core::Message& message);
    core::Status splitIfDue(const core::Message& message);
    core::Status checkFreeSpace();
    void stopWriting(const std::string& reason, const core::Status& error);
    void publishCounters();
    core::Status closeFile();
    core::Status writeDropRecord();

    RecorderOptions options_;
    std::shared_ptr<core::MessageQueue> queue_;
    LogWriter writer_;
    std::thread thread_;
    bool writing_ = true;  // writer thread only
    int fileIndex_ = 0;
    core::Stamp fileFirstReceive_;
    bool fileHasMessages_ = false;
    std::chrono::steady_clock::time_point lastSpaceCheck_{};
    std::atomic<int64_t> lastBeatNs_{0};

    mutable std::mutex mutex_;
    RecorderCounters counters_;
    core::Status error_;
    std::string stopReason_;
};

}  // namespace livgm::recorder
