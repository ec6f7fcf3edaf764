// SPDX-License-Identifier: MIT
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <thread>
#include <utility>

#include "livgm/recorder/output_file.hpp"

namespace livgm::recorder {

using core::Status;
using core::StatusCode;

namespace {

std::string hintFor(int error) {
    switch (error) {
        case ENOSPC:
            return " (the disk is full: free space or record to another --out)";
        case EDQUOT:
            return " (the disk quota is used up)";
        case EIO:
            return " (the storage device reported an I/O error: check the disk and cable)";
        default:
            return "";
    }
}

// A file without a name in `directory`: its space goes back to the filesystem when it is closed,
// or when the process dies, so a crash leaves nothing behind. O_TMPFILE where the filesystem
// has it; elsewhere (vfat on an SD card) a named file unlinked at once.
int openUnnamedFileIn(const std::string& directory) {
    const int fd = ::open(directory.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
    if (fd >= 0 || (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL)) return fd;
    std::string name = directory + "/.livgm-reserve-XXXXXX";
    const int named = ::mkostemp(name.data(), O_CLOEXEC);
    if (named >= 0) ::unlink(name.c_str());
    return named;
}

std::string directoryOf(const std::string& path) {
    const std::string parent = std::filesystem::path(path).parent_path().string();
    return parent.empty() ? "." : parent;
}

class PosixOutputFile final : public OutputFile {
  public:
    PosixOutputFile(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
    ~PosixOutputFile() override {
        stopSyncer();
        releaseReserve();
        if (fd_ >= 0) ::close(fd_);
    }

    Status write(std::span<const uint8_t> bytes) override {
        while (!bytes.empty()) {
            const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) return failure("writing");
            bytes = bytes.subspan(static_cast<size_t>(n));
        }
        return Status::ok();
    }
    Status sync() override {
        if (Status s = takeSyncerError(); !s.isOk()) return s;
        return ::fsync(fd_) == 0 ? Status::ok() : failure("fsync of");
    }
    Status syncSoon() override {
        if (Status s = takeSyncerError(); !s.isOk()) return s;
        {
            std::lock_guard lock(syncMutex_);
            syncRequested_ = true;  // requests while one runs merge into the next
        }
        if (!syncer_.joinable()) syncer_ = std::thread([this] { runSyncer(); });
        syncWanted_.notify_one();
        return Status::ok();
    }
    Status truncate(uint64_t size) override {
        if (::ftruncate(fd_, static_cast<off_t>(size)) != 0) return failure("truncating");
        if (::lseek(fd_, static_cast<off_t>(size), SEEK_SET) < 0) return failure("seeking in");
        return Status::ok();
    }
    Status reserve(uint64_t bytes) override {
        if (reserveFd_ < 0) reserveFd_ = openUnnamedFileIn(directoryOf(path_));
        if (reserveFd_ < 0) return fileError("making room for the index beside", path_, errno);
        // posix_fallocate returns the error instead of setting errno.
        const int error = ::posix_fallocate(reserveFd_, 0, static_cast<off_t>(bytes));
        if (error != 0) return fileError("setting aside room for the index of", path_, error);
        return Status::ok();
    }
    void releaseReserve() override {
        if (reserveFd_ < 0) return;
        // The blocks are free once ftruncate returns; close alone may free them later.
        (void)::ftruncate(reserveFd_, 0);
        ::close(reserveFd_);
        reserveFd_ = -1;
    }
    Status close() override {
        releaseReserve();
        if (fd_ < 0) return Status::ok();
        stopSyncer();
        if (Status s = takeSyncerError(); !s.isOk()) {
            ::close(fd_);
            fd_ = -1;
            return s;
        }
        const int result = ::close(fd_);
        fd_ = -1;
        return result == 0 ? Status::ok() : failure("closing");
    }
    const std::string& path() const override { return path_; }

  private:
    Status failure(const char* what) const { return fileError(what, path_, errno); }

    // One thread per file runs fdatasync when asked: the writer never waits for the disk
    // to flush, and the disk is never more than one flush behind the writer.
    void runSyncer() {
        std::unique_lock lock(syncMutex_);
        for (;;) {
            syncWanted_.wait(lock, [&] { return syncRequested_ || stopSyncer_; });
            if (!syncRequested_) return;
            syncRequested_ = false;
            lock.unlock();
            const int result = ::fdatasync(fd_);
            const int error = errno;
            lock.lock();
            if (result != 0 && syncError_ == 0) syncError_ = error;
        }
    }
    void stopSyncer() {
        if (!syncer_.joinable()) return;
        {
            std::lock_guard lock(syncMutex_);
            stopSyncer_ = true;
        }
        syncWanted_.notify_one();
        syncer_.join();
    }
    Status takeSyncerError() {
        std::lock_guard lock(syncMutex_);
        if (syncError_ == 0) return Status::ok();
        const int error = std::exchange(syncError_, 0);
        return fileError("fdatasync of", path_, error);
    }

    int fd_;
    std::string path_;
    int reserveFd_ = -1;  // the unnamed file that holds the space set aside
    std::thread syncer_;
    std::mutex syncMutex_;
    std::condition_variable syncWanted_;
    bool syncRequested_ = false;
    bool stopSyncer_ = false;
    int syncError_ = 0;
};

}  // namespace

Status fileError(const std::string& what, const std::string& path, int error) {
    return Status(StatusCode::IoError,
                  what + " " + path + " failed: " + std::strerror(error) + hintFor(error));
}

core::Result<std::unique_ptr<OutputFile>> createPosixFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) {
        return Status(StatusCode::IoError,
                      "cannot create " + path + ": " + std::strerror(errno) +
                          (errno == EEXIST ? " (it exists; pick another --out)" : ""));
    }
    return std::unique_ptr<OutputFile>(new PosixOutputFile(fd, path));
}

}  // namespace livgm::recorder
