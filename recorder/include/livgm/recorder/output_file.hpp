// SPDX-License-Identifier: MIT
// OutputFile: the few file operations a log writer needs. The real one is a POSIX file; tests put
// a failing or stalling one underneath to show what the recorder does when the disk misbehaves.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "livgm/core/status.hpp"

namespace livgm::recorder {

class OutputFile {
  public:
    virtual ~OutputFile() = default;
    // Writes every byte or fails; after a failure part of the bytes may be on disk.
    virtual core::Status write(std::span<const uint8_t> bytes) = 0;
    // Pushes what was written to the storage device (fsync), and waits for it.
    virtual core::Status sync() = 0;
    // Starts pushing what was written so far to the device and returns at once, so the next
    // chunk is written while the disk flushes the last one. A failure is returned by a later
    // call. The default waits.
    virtual core::Status syncSoon() { return sync(); }
    // Cuts the file back to `size` bytes: how a writer takes back a half-written record.
    virtual core::Status truncate(uint64_t size) = 0;
    // Sets disk space aside, `bytes` in all (a call may only grow it), that no write of this
    // or any other file can take: the room a log's index needs when the disk fills up with
    // data and the space a cut-back write frees is taken by another writer first.
    virtual core::Status reserve(uint64_t bytes) = 0;
    // Gives the space set aside back to the filesystem, for this file's next writes.
    virtual void releaseReserve() = 0;
    virtual core::Status close() = 0;
    virtual const std::string& path() const = 0;
};

// "writing <path> failed: <strerror>" plus what to do about it (disk full, I/O error).
core::Status fileError(const std::string& what, const std::string& path, int error);

// Creates a new file; it must not exist.
core::Result<std::unique_ptr<OutputFile>> createPosixFile(const std::string& path);

}  // namespace livgm::recorder
