// SPDX-License-Identifier: MIT
#include "command_channel.hpp"

namespace livgm::drivers::livox {

uint16_t CommandChannel::nextSequence() {
    // Like the vendor, never 0; skip numbers still waiting for an ACK.
    do {
        sequence_ = static_cast<uint16_t>(sequence_ == 0xFFFF ? 1 : sequence_ + 1);
    } while (pending_.count(sequence_));
    return sequence_;
}

void CommandChannel::send(const net::Endpoint& to, uint8_t set, uint8_t id, std::vector<uint8_t> payload,
                          Reply reply, FrameType type) {
    const uint16_t seq = nextSequence();
    ControlFrame frame{type, seq, set, id, std::move(payload)};
    Pending p{to, encodeFrame(frame), set, id, std::move(reply), Clock::now() + kTimeout, kTries - 1};
    (void)socket_.sendTo(to, p.bytes);  // a failed send is retried like a lost one
    pending_.emplace(seq, std::move(p));
}

bool CommandChannel::onAck(const ControlFrame& ack) {
    const auto it = pending_.find(ack.sequence);
    if (it == pending_.end() || it->second.set != ack.commandSet || it->second.id != ack.commandId) return false;
    Reply reply = std::move(it->second.reply);
    pending_.erase(it);
    if (reply) reply(ack);
    return true;
}

void CommandChannel::poll(Clock::time_point now) {
    std::vector<Reply> failed;
    for (auto it = pending_.begin(); it != pending_.end();) {
        Pending& p = it->second;
        if (now < p.deadline) {
            ++it;
            continue;
        }
        if (p.triesLeft > 0) {
            --p.triesLeft;
            p.deadline = now + kTimeout;
            (void)socket_.sendTo(p.to, p.bytes);
            ++it;
        } else {
            ++timeouts_;
            failed.push_back(std::move(p.reply));
            it = pending_.erase(it);
        }
    }
    // Replies run after the table is consistent: they may send new commands or clear().
    for (auto& reply : failed) {
        if (reply) reply(std::nullopt);
    }
}

}  // namespace livgm::drivers::livox
