// CommandChannel on real loopback sockets: ACK matching by sequence and command, timeouts and
// bounded retries.
#include <gtest/gtest.h>
#include <poll.h>

#include <thread>

#include "../../../drivers/livox/command_channel.hpp"

namespace livgm::drivers::livox {
namespace {

using namespace std::chrono_literals;

struct Pair {
    net::UdpSocket host = net::UdpSocket::bind({0x7F000001, 0}).value();
    net::UdpSocket device = net::UdpSocket::bind({0x7F000001, 0}).value();
};

std::vector<ControlFrame> receiveAll(const net::UdpSocket& socket) {
    std::vector<ControlFrame> frames;
    std::array<uint8_t, 2048> buffer;
    net::Endpoint from;
    while (auto n = socket.receive(buffer, from)) {
        ControlFrame f;
        if (parseFrame(std::span(buffer).first(*n), f) == FrameError::None) frames.push_back(f);
    }
    return frames;
}

void waitReadable(const net::UdpSocket& socket) {
    pollfd p{socket.fd(), POLLIN, 0};
    ::poll(&p, 1, 1000);
}

}  // namespace

TEST(CommandChannel, MatchesAcksBySequenceAndCommand) {
    Pair pair;
    CommandChannel channel(pair.host);
    std::optional<ControlFrame> reply;
    bool called = false;
    channel.send(pair.device.local(), 0, 3, {}, [&](const auto& ack) { called = true, reply = ack; });
    waitReadable(pair.device);
    const auto sent = receiveAll(pair.device);
    ASSERT_EQ(sent.size(), 1u);
    EXPECT_EQ(sent[0].type, FrameType::Command);
    // An ACK with the right sequence but another command is not the answer.
    EXPECT_FALSE(channel.onAck({FrameType::Ack, sent[0].sequence, 0, 4, {0}}));
    EXPECT_FALSE(channel.onAck({FrameType::Ack, static_cast<uint16_t>(sent[0].sequence + 1), 0, 3, {0}}));
    EXPECT_FALSE(called);
    EXPECT_TRUE(channel.onAck({FrameType::Ack, sent[0].sequence, 0, 3, {0, 1, 0, 0, 0, 0, 0}}));
    ASSERT_TRUE(called && reply.has_value());
    EXPECT_EQ(reply->payload.size(), 7u);
    EXPECT_EQ(channel.pendingCount(), 0u);
    EXPECT_FALSE(channel.onAck({FrameType::Ack, sent[0].sequence, 0, 3, {0}}));  // a late duplicate
}

TEST(CommandChannel, RetriesTwiceThenGivesUp) {
    Pair pair;
    CommandChannel channel(pair.host);
    int replies = 0;
    bool timedOut = false;
    channel.send(pair.device.local(), 1, 6, {2}, [&](const auto& ack) { ++replies, timedOut = !ack; });
    // Drive the clock by hand: each deadline is 500 ms after the last try.
    auto now = Clock::now();
    for (int i = 0; i < 2; ++i) {
        now += CommandChannel::kTimeout + 1ms;
        channel.poll(now);
        EXPECT_EQ(replies, 0);
    }
    now += CommandChannel::kTimeout + 1ms;
    channel.poll(now);
    EXPECT_EQ(replies, 1);
    EXPECT_TRUE(timedOut);
    EXPECT_EQ(channel.timeouts(), 1u);
    std::this_thread::sleep_for(50ms);
    const auto sent = receiveAll(pair.device);
    ASSERT_EQ(sent.size(), 3u);  // the first try and two retries, all with one sequence number
    EXPECT_EQ(sent[0].sequence, sent[2].sequence);
    EXPECT_EQ(sent[1].payload, std::vector<uint8_t>{2});
}

TEST(CommandChannel, SequenceNumbersSkipZeroAndPendingOnes) {
    Pair pair;
    CommandChannel channel(pair.host);
    for (int i = 0; i < 70000; ++i) {
        channel.send(pair.device.local(), 0, 3, {}, {});
        if (i % 1000 == 0) receiveAll(pair.device);
        ASSERT_LE(channel.pendingCount(), 65535u);
        if (channel.pendingCount() > 10) channel.clear();
    }
    receiveAll(pair.device);
    channel.clear();
    uint16_t last = 0;
    for (int i = 0; i < 3; ++i) {
        channel.send(pair.device.local(), 0, 3, {}, {});
        waitReadable(pair.device);
        for (const auto& f : receiveAll(pair.device)) {
            EXPECT_NE(f.sequence, 0);
            EXPECT_NE(f.sequence, last);
            last = f.sequence;
        }
    }
}

}  // namespace livgm::drivers::livox
