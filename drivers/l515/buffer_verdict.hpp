// SPDX-License-Identifier: MIT
// What one dequeued V4L2 buffer is worth: a good frame, a frame the kernel flagged broken, or a
// short one; how many frames the sequence says were lost before it; and what its timestamp
// means. Kept free of I/O so that the fuzz target drives the same code as the driver.
#pragma once

#include <linux/videodev2.h>

#include <cstddef>
#include <cstdint>
#include <optional>

namespace livgm::drivers::l515 {

enum class BufferKind { Good, ErrorFlagged, Short };

struct BufferVerdict {
    BufferKind kind = BufferKind::Good;
    uint32_t lostBefore = 0;       // frames the sequence skipped since the last buffer
    bool restarted = false;        // the sequence went back: the stream started over
    bool monotonic = false;        // the timestamp is CLOCK_MONOTONIC (else: unknown or copied)
    bool startOfFrame = false;     // taken at the frame's start (SOE), else at its end (EOF)
    int64_t timestampNs = 0;
};

// Follows one stream's sequence numbers (uvcvideo counts every frame, so a gap is lost frames).
class SequenceTracker {
  public:
    // Frames lost before `sequence`; sets `restarted` when it went backwards (or jumped so far
    // that it must have started over), which counts no loss.
    uint32_t lostBefore(uint32_t sequence, bool& restarted);
    void reset() { last_.reset(); }

  private:
    std::optional<uint32_t> last_;
};

// `expectedBytes`: the negotiated sizeimage. A buffer with fewer bytes is short even when the
// kernel did not flag it (uvcvideo flags it, unless told otherwise; another driver may not).
BufferVerdict inspectBuffer(const v4l2_buffer& buffer, size_t expectedBytes, SequenceTracker& sequence);

}  // namespace livgm::drivers::l515
