// A real file on disk whose writes can be made to fail (a full disk) or to hang (a dying USB
// disk), to show what the recorder does when the disk misbehaves.
#pragma once

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <mutex>

#include "livgm/recorder/output_file.hpp"

namespace livgm::recorder::testing {

struct DiskFaults {
    // Writes that would take the file past this size fail with "No space left on device",
    // after writing the part that fits, as a real full disk does.
    std::atomic<uint64_t> capacityBytes{UINT64_MAX};
    // While set, write() waits.
    std::mutex mutex;
    std::condition_variable released;
    bool hang = false;

    void setHang(bool on) {
        {
            std::lock_guard lock(mutex);
            hang = on;
        }
        released.notify_all();
    }
};

class FaultyFile final : public OutputFile {
  public:
    FaultyFile(std::unique_ptr<OutputFile> real, DiskFaults& faults)
        : real_(std::move(real)), faults_(faults) {}

    core::Status write(std::span<const uint8_t> bytes) override {
        {
            std::unique_lock lock(faults_.mutex);
            faults_.released.wait(lock, [&] { return !faults_.hang; });
        }
        const uint64_t room = faults_.capacityBytes > size_ ? faults_.capacityBytes - size_ : 0;
        const size_t n = std::min<uint64_t>(room, bytes.size());
        if (auto s = real_->write(bytes.first(n)); !s.isOk()) return s;
        size_ += n;
        if (n < bytes.size()) {
            return fileError("writing", path(), ENOSPC);
        }
        return core::Status::ok();
    }
    core::Status sync() override { return real_->sync(); }
    core::Status truncate(uint64_t size) override {
        size_ = size;
        return real_->truncate(size);
    }
    core::Status close() override { return real_->close(); }
    const std::string& path() const override { return real_->path(); }

  private:
    std::unique_ptr<OutputFile> real_;
    DiskFaults& faults_;
    uint64_t size_ = 0;
};

// An OpenLogFile that puts every file of a recording on the same faulty disk.
inline auto openOnFaultyDisk(DiskFaults& faults) {
    return [&faults](const std::string& path) -> core::Result<std::unique_ptr<OutputFile>> {
        auto real = createPosixFile(path);
        if (!real.isOk()) return real.status();
        return std::unique_ptr<OutputFile>(new FaultyFile(std::move(real).value(), faults));
    };
}

}  // namespace livgm::recorder::testing
