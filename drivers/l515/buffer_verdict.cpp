// SPDX-License-Identifier: MIT
#include "buffer_verdict.hpp"

namespace livgm::drivers::l515 {
namespace {

// A forward jump this large is not a run of lost frames (a day at 30 Hz is 2.6 million).
constexpr uint32_t kLargestGap = 1u << 24;

}  // namespace

uint32_t SequenceTracker::lostBefore(uint32_t sequence, bool& restarted) {
    restarted = false;
    uint32_t lost = 0;
    if (last_) {
        const uint32_t step = sequence - *last_;  // modulo 2^32, so a wrap is a step of one
        if (step == 0 || step > kLargestGap) restarted = true;
        else lost = step - 1;
    }
    last_ = sequence;
    return lost;
}

BufferVerdict inspectBuffer(const v4l2_buffer& buffer, size_t expectedBytes, SequenceTracker& sequence) {
    BufferVerdict v;
    v.lostBefore = sequence.lostBefore(buffer.sequence, v.restarted);
    if (buffer.flags & V4L2_BUF_FLAG_ERROR) v.kind = BufferKind::ErrorFlagged;
    else if (buffer.bytesused < expectedBytes) v.kind = BufferKind::Short;
    v.monotonic = (buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    v.startOfFrame = (buffer.flags & V4L2_BUF_FLAG_TSTAMP_SRC_MASK) == V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
    // tv_sec and tv_usec come from the kernel (or a fuzzer): keep the arithmetic in range.
    const int64_t seconds = static_cast<int64_t>(buffer.timestamp.tv_sec);
    const int64_t micros = static_cast<int64_t>(buffer.timestamp.tv_usec);
    if (seconds >= 0 && seconds < (int64_t{1} << 32) && micros >= 0 && micros < 1'000'000) {
        v.timestampNs = seconds * 1'000'000'000 + micros * 1000;
    } else {
        v.monotonic = false;  // no usable time: the driver falls back to its receive time
    }
    return v;
}

}  // namespace livgm::drivers::l515
