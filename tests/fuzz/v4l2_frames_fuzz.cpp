// libFuzzer target for what the L515 driver takes from the kernel: dequeued v4l2_buffer records
// (flags, bytesused, sequence, timestamp, as uvcvideo or any other driver may fill them) through
// the buffer verdict, the frame bytes through the depth conversion, sysfs text through the
// modalias parser, and the fake V4L2 node's state machine under any sequence of calls. The
// first byte picks the part.
#include <poll.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

#include "../../drivers/l515/buffer_verdict.hpp"
#include "../../drivers/l515/fake_video_node.hpp"
#include "../../drivers/l515/l515_discovery.hpp"
#include "../../drivers/l515/l515_formats.hpp"

using namespace livgm::drivers::l515;

namespace {

struct BufferRecord {  // what the fuzzer controls of one dequeued buffer
    uint32_t flags, bytesused, sequence;
    int64_t seconds, micros;
};

void buffers(const uint8_t* data, size_t size) {
    SequenceTracker sequence;
    const size_t expected = 1000;
    for (size_t at = 0; at + sizeof(BufferRecord) <= size; at += sizeof(BufferRecord)) {
        BufferRecord r;
        std::memcpy(&r, data + at, sizeof r);
        v4l2_buffer b{};
        b.flags = r.flags, b.bytesused = r.bytesused, b.sequence = r.sequence;
        b.timestamp.tv_sec = r.seconds, b.timestamp.tv_usec = r.micros;
        const BufferVerdict v = inspectBuffer(b, expected, sequence);
        // A good frame is whole and unflagged; a usable time is never negative.
        if (v.kind == BufferKind::Good && ((b.flags & V4L2_BUF_FLAG_ERROR) || b.bytesused < expected)) std::abort();
        if (v.monotonic && v.timestampNs < 0) std::abort();
        if (v.restarted && v.lostBefore != 0) std::abort();
        if (v.lostBefore >= (1u << 24)) std::abort();
    }
}

void depth(const uint8_t* data, size_t size) {
    std::vector<uint16_t> raw(size / 2), mm(size / 2);
    if (raw.empty()) return;
    std::memcpy(raw.data(), data, raw.size() * 2);
    quarterMillimetresToMillimetres(raw.data(), mm.data(), raw.size());
    for (size_t i = 0; i < raw.size(); ++i)
        if (std::abs(int(mm[i]) * 4 - int(raw[i])) > 2) std::abort();
}

void modalias(const uint8_t* data, size_t size) {
    const auto ids = parseUsbModalias(std::string_view(reinterpret_cast<const char*>(data), size));
    if (ids && size < 14) std::abort();
}

// Any sequence of the calls a driver makes, with fuzzed arguments: the fake must answer each
// with 0 or an errno, and never hand out memory it does not have.
void node(const uint8_t* data, size_t size) {
    // The L515's formats at small sizes: the same state machine, with buffers cheap enough
    // for many thousands of runs a second.
    FakeVideoNodeSpec spec = l515DepthNodeSpec("/dev/video2");
    for (auto& f : spec.formats) f.sizes = {{64, 48}, {32, 24}, {16, 12}};
    spec.deliverErrorFrames = size & 1;
    auto n = FakeVideoNode::create(spec);
    auto a = n->open().value();
    auto b = n->open().value();
    static const std::vector<uint8_t> frame(64 * 48 * 2);
    for (size_t at = 0; at + 4 <= size; at += 4) {
        VideoDevice& d = (data[at] & 0x80) ? *b : *a;
        const uint8_t op = data[at] & 0x0F, x = data[at + 1], y = data[at + 2], z = data[at + 3];
        int error = 0;
        switch (op) {
            case 0: {
                v4l2_format f{};
                f.type = x & 1 ? V4L2_BUF_TYPE_VIDEO_CAPTURE : x;
                f.fmt.pix.width = y, f.fmt.pix.height = z;
                f.fmt.pix.pixelformat = (x & 2) ? V4L2_PIX_FMT_GREY : V4L2_PIX_FMT_Z16;
                error = d.ioctl(VIDIOC_S_FMT, &f);
                break;
            }
            case 1: {
                v4l2_requestbuffers r{};
                r.count = x % 6;  // each buffer is a frame of up to 1.5 MB: few keep the fuzzer fast
                r.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, r.memory = y & 1 ? V4L2_MEMORY_MMAP : y;
                error = d.ioctl(VIDIOC_REQBUFS, &r);
                break;
            }
            case 2:
            case 3: {
                v4l2_buffer buf{};
                buf.index = x, buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, buf.memory = V4L2_MEMORY_MMAP;
                error = d.ioctl(op == 2 ? VIDIOC_QBUF : VIDIOC_DQBUF, &buf);
                if (op == 3 && error == 0 && buf.bytesused > buf.length) std::abort();
                break;
            }
            case 4: {
                v4l2_buffer buf{};
                buf.index = x, buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
                error = d.ioctl(VIDIOC_QUERYBUF, &buf);
                if (error == 0) {
                    int mapError = 0;
                    auto* p = static_cast<uint8_t*>(d.mmap(buf.length, buf.m.offset, mapError));
                    if (p && buf.length > 0) p[buf.length - 1] = 1;  // ASan: the mapping is that long
                }
                break;
            }
            case 5:
            case 6: {
                int type = x & 1 ? V4L2_BUF_TYPE_VIDEO_CAPTURE : x;
                error = d.ioctl(op == 5 ? VIDIOC_STREAMON : VIDIOC_STREAMOFF, &type);
                break;
            }
            case 7: (void)n->deliver(frame.data(), std::min<size_t>(frame.size(), size_t{x} * 96), y, z & 1); break;
            case 8: (void)d.poll(POLLIN, 0); break;
            case 9: n->unplug(); break;
            case 10:
                n->replug();
                if (auto fresh = n->open(); fresh.isOk()) ((x & 1) ? b : a) = std::move(fresh).value();
                break;
            default: {
                v4l2_streamparm p{};
                p.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
                error = d.ioctl(x & 1 ? VIDIOC_S_PARM : VIDIOC_G_PARM, &p);
            }
        }
        if (error != 0 && error != EINVAL && error != EBUSY && error != EAGAIN && error != ENODEV) std::abort();
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    switch (data[0] % 4) {
        case 0: buffers(data + 1, size - 1); break;
        case 1: depth(data + 1, size - 1); break;
        case 2: modalias(data + 1, size - 1); break;
        case 3: node(data + 1, size - 1); break;
    }
    return 0;
}
