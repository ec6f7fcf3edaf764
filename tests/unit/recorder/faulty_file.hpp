// A real file on disk whose writes can be made to fail (a full disk) or to hang (a dying USB
// disk), to show what the recorder does when the disk misbehaves.
#pragma once

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <mutex>
#include <utility>

#include "livgm/recorder/output_file.hpp"

namespace livgm::recorder::testing {

struct DiskFaults {
    // The disk's size. Writes and reserves of all the files on it that would take them past
    // this fail with "No space left on device", a write after writing the part that fits, as
    // a real full disk does.
    std::atomic<uint64_t> capacityBytes{UINT64_MAX};
    // When set, the space a file frees by cutting itself back is taken at once by another
    // writer on the same disk (the camera's, another process's), as happens on a shared disk.
    std::atomic<bool> freedSpaceIsTaken{false};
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

    // Takes up to `bytes` of the free space and says how much it got.
    uint64_t take(uint64_t bytes) {
        std::lock_guard lock(spaceMutex);
        const uint64_t room = capacityBytes > usedBytes ? capacityBytes - usedBytes : 0;
        const uint64_t got = std::min(room, bytes);
        usedBytes += got;
        return got;
    }
    void giveBack(uint64_t bytes) {
        std::lock_guard lock(spaceMutex);
        usedBytes -= bytes;
    }

  private:
    std::mutex spaceMutex;
    uint64_t usedBytes = 0;
};

class FaultyFile final : public OutputFile {
  public:
    FaultyFile(std::unique_ptr<OutputFile> real, DiskFaults& faults)
        : real_(std::move(real)), faults_(faults) {}
    ~FaultyFile() override { FaultyFile::releaseReserve(); }

    core::Status write(std::span<const uint8_t> bytes) override {
        {
            std::unique_lock lock(faults_.mutex);
            faults_.released.wait(lock, [&] { return !faults_.hang; });
        }
        const size_t n = faults_.take(bytes.size());
        if (auto s = real_->write(bytes.first(n)); !s.isOk()) return s;
        size_ += n;
        if (n < bytes.size()) {
            return fileError("writing", path(), ENOSPC);
        }
        return core::Status::ok();
    }
    core::Status sync() override { return real_->sync(); }
    core::Status truncate(uint64_t size) override {
        if (size < size_ && !faults_.freedSpaceIsTaken) faults_.giveBack(size_ - size);
        size_ = size;
        return real_->truncate(size);
    }
    core::Status reserve(uint64_t bytes) override {
        if (bytes > reserved_) {
            const uint64_t got = faults_.take(bytes - reserved_);
            reserved_ += got;  // a real fallocate may keep what it got, too
            if (reserved_ < bytes) return fileError("setting aside room in", path(), ENOSPC);
        }
        return real_->reserve(bytes);
    }
    void releaseReserve() override {
        faults_.giveBack(std::exchange(reserved_, 0));
        real_->releaseReserve();
    }
    core::Status close() override {
        releaseReserve();
        return real_->close();
    }
    const std::string& path() const override { return real_->path(); }

  private:
    std::unique_ptr<OutputFile> real_;
    DiskFaults& faults_;
    uint64_t size_ = 0;
    uint64_t reserved_ = 0;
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
