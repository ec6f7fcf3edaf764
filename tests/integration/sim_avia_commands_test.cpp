// The simulated Avia's command port, driven over real UDP on loopback by a small SDK 1 host
// built from the driver's own command channel: every general and LiDAR command of SDK 1 with
// its reply layout (shared/notes/livox-sdk1-protocol.md §5), malformed and unknown requests,
// the state a command changes (work mode, UTC time, IP, reboot), and Push Abnormal Status.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <poll.h>
#include <set>
#include <thread>

#include "../../drivers/livox/command_channel.hpp"
#include "../../drivers/livox/data_packet.hpp"
#include "../../drivers/livox/little_endian.hpp"
#include "../../drivers/livox/status_word.hpp"
#include "../../drivers/sim/sim_avia.hpp"

namespace livgm::drivers {
namespace {

using namespace std::chrono_literals;
using namespace livox;
using Bytes = std::vector<uint8_t>;

constexpr uint32_t kHost = 0x7F000001;

template <typename T>
T field(const Bytes& b, size_t at) { return readLittleEndian<T>(b.data() + at); }

template <typename T>
void put(Bytes& out, T v) { appendLittleEndian(out, v); }

// Each test its own device address and discovery port, so ctest may run them side by side.
struct Addresses {
    uint32_t device;
    uint16_t discoveryPort;
};
Addresses addressesFor(int test) { return {0x7F0000A0u + 4u * test, static_cast<uint16_t>(56320 + test)}; }

std::unique_ptr<sim::SimAvia> makeSim(const Addresses& a, const std::string& timeSync = "none") {
    sim::SimAviaOptions o;
    o.ip = a.device;
    o.host = {kHost, a.discoveryPort};
    o.initSeconds = 0.4;
    o.bootSeconds = 0.3;
    o.timeSync = timeSync == "pps" ? TimestampType::Pps : TimestampType::NoSync;
    auto world = sim::World::fromDescription(core::WorldDescription{}, core::rigNow());
    EXPECT_TRUE(world.isOk());
    auto avia = std::make_unique<sim::SimAvia>(o, world.value());
    core::Bus none;
    EXPECT_TRUE(avia->configure(none).isOk());
    EXPECT_TRUE(avia->start().isOk());
    return avia;
}

// A minimal SDK 1 host: a command socket, a data socket, the driver's command channel.
class TestHost {
  public:
    explicit TestHost(uint32_t device, uint16_t discoveryPort = 0) : device_{device, kDeviceCommandPort} {
        command_ = net::UdpSocket::bind({kHost, 0}).value();
        data_ = net::UdpSocket::bind({kHost, 0}).value();
        if (discoveryPort) discovery_ = net::UdpSocket::bind({kHost, discoveryPort}, true).value();
        channel_ = std::make_unique<CommandChannel>(command_);
    }

    void retarget(uint32_t device) { device_ = {device, kDeviceCommandPort}; }

    // One request and its ACK (empty after every retry timed out).
    std::optional<ControlFrame> request(uint8_t set, uint8_t id, Bytes payload,
                                        FrameType type = FrameType::Command) {
        std::optional<ControlFrame> reply;
        bool done = false;
        channel_->send(device_, set, id, std::move(payload),
                       [&](const std::optional<ControlFrame>& ack) { reply = ack, done = true; }, type);
        const auto deadline = Clock::now() + 3s;
        while (!done && Clock::now() < deadline) pump(10ms);
        return reply;
    }

    std::optional<ControlFrame> handshake() {
        Handshake h;
        h.hostIp = {127, 0, 0, 1};
        h.commandPort = command_.local().port;
        h.dataPort = h.imuPort = data_.local().port;
        return request(0, general::kHandshake, encodeHandshake(h), FrameType::Ack);
    }

    std::optional<Heartbeat> heartbeat() {
        const auto ack = request(0, general::kHeartbeat, {});
        return ack ? decodeHeartbeatAck(ack->payload) : std::nullopt;
    }

    bool waitForState(WorkState state, std::chrono::milliseconds limit) {
        const auto deadline = Clock::now() + limit;
        while (Clock::now() < deadline) {
            if (const auto beat = heartbeat(); beat && beat->state == state) return true;
            std::this_thread::sleep_for(50ms);
        }
        return false;
    }

    // Reads the command socket, handing ACKs to the channel and keeping device messages.
    void pump(std::chrono::milliseconds wait) {
        pollfd p{command_.fd(), POLLIN, 0};
        ::poll(&p, 1, static_cast<int>(wait.count()));
        std::array<uint8_t, 2048> buffer;
        net::Endpoint from;
        while (auto n = command_.receive(buffer, from)) {
            ControlFrame f;
            if (parseFrame(std::span(buffer).first(*n), f) != FrameError::None) continue;
            if (f.type == FrameType::Ack) channel_->onAck(f);
            if (f.type == FrameType::Message) messages.push_back({f, Clock::now()});
        }
        channel_->poll(Clock::now());
    }

    // The data packets that arrive within `window`.
    std::vector<PacketHeader> collectData(std::chrono::milliseconds window,
                                          std::vector<PacketPoint>* points = nullptr,
                                          std::vector<int64_t>* arrivals = nullptr) {
        std::vector<PacketHeader> headers;
        receiveFor(data_, window, [&](std::span<const uint8_t> datagram, const net::Endpoint&) {
            PacketHeader h;
            std::vector<PacketPoint> pts;
            ImuRecord imu;
            if (parseDataPacket(datagram, h, pts, imu) != PacketError::None) return;
            headers.push_back(h);
            if (arrivals) arrivals->push_back(core::rigNow().nanoseconds());
            if (points) points->insert(points->end(), pts.begin(), pts.end());
        });
        return headers;
    }

    // The source addresses of the broadcasts heard on the discovery port.
    std::vector<uint32_t> broadcastsWithin(std::chrono::milliseconds window) {
        std::vector<uint32_t> sources;
        receiveFor(discovery_, window, [&](std::span<const uint8_t> datagram, const net::Endpoint& from) {
            ControlFrame f;
            if (parseFrame(datagram, f) == FrameError::None && f.commandId == general::kBroadcast)
                sources.push_back(from.address);
        });
        return sources;
    }

    struct Message {
        ControlFrame frame;
        Clock::time_point at;
    };
    std::vector<Message> messages;

  private:
    template <typename OnDatagram>
    static void receiveFor(const net::UdpSocket& socket, std::chrono::milliseconds window, OnDatagram&& on) {
        const auto deadline = Clock::now() + window;
        std::array<uint8_t, 2048> buffer;
        while (Clock::now() < deadline) {
            pollfd p{socket.fd(), POLLIN, 0};
            ::poll(&p, 1, 10);
            net::Endpoint from;
            while (auto n = socket.receive(buffer, from)) on(std::span<const uint8_t>(buffer).first(*n), from);
        }
    }

    net::Endpoint device_;
    net::UdpSocket command_, data_, discovery_;
    std::unique_ptr<CommandChannel> channel_;
};

Bytes u16s(std::initializer_list<uint16_t> values) {
    Bytes b;
    for (uint16_t v : values) put<uint16_t>(b, v);
    return b;
}

Bytes concat(Bytes a, const Bytes& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// The reply a request must get: its return code, its length, and any fields to check.
struct Case {
    const char* what;
    uint8_t set, id;
    Bytes payload;
    uint8_t ret;
    size_t length;
    std::function<void(const Bytes&)> check = nullptr;
    const char* counter = nullptr;  // the simulator counter a failure must raise
};

// A simulated Avia and a host connected to it, the device in its normal state.
class SimAviaCommands : public ::testing::Test {
  protected:
    void connect(int test, const std::string& timeSync = "none") {
        addresses_ = addressesFor(test);
        avia_ = makeSim(addresses_, timeSync);
        host_ = std::make_unique<TestHost>(addresses_.device, addresses_.discoveryPort);
        ASSERT_TRUE(host_->handshake());
        ASSERT_TRUE(host_->waitForState(WorkState::Normal, 3s));
    }
    Addresses addresses_;
    std::unique_ptr<sim::SimAvia> avia_;
    std::unique_ptr<TestHost> host_;
};

TEST_F(SimAviaCommands, EveryCommandGetsTheDevicesReplyLayout) {
    ASSERT_NO_FATAL_FAILURE(connect(0));
    auto& avia = avia_;
    auto& host = *host_;

    Bytes extrinsic;
    for (float v : {1.5f, -2.25f, 90.0f}) put<float>(extrinsic, v);
    for (int32_t v : {120, -35, 2000}) put<int32_t>(extrinsic, v);
    const Bytes staticIp = {1, 127, 0, 0, 201, 255, 0, 0, 0, 127, 0, 0, 1};
    const Bytes utc = concat({26, 12, 18, 9}, [] { Bytes b; put<uint32_t>(b, 1'234'567'890u); return b; }());
    const auto kv = [](uint16_t key, uint8_t value) { return concat(u16s({key, 1}), {value}); };

    const std::vector<Case> cases = {
        {"device info", 0, 0x02, {}, 0, 5, [](const Bytes& b) { EXPECT_EQ(b[1], 3); }},
        {"heartbeat", 0, 0x03, {}, 0, 7, [](const Bytes& b) { EXPECT_EQ(b[1], 1); }},
        {"stop sampling", 0, 0x04, {0}, 0, 1},
        {"sampling value 7", 0, 0x04, {7}, 1, 1, nullptr, "commands_refused"},
        {"Cartesian coordinates", 0, 0x05, {0}, 0, 1},
        {"set static IP", 0, 0x08, staticIp, 0, 1},
        {"get IP information", 0, 0x09, {}, 0, 14,
         [&](const Bytes& b) { EXPECT_EQ(Bytes(b.begin() + 1, b.end()), staticIp); }},
        {"write high sensitivity off and slot 4", 0, 0x0B, concat(kv(1, 0), kv(3, 4)), 0, 4,
         [](const Bytes& b) { EXPECT_EQ(field<uint16_t>(b, 1), 0); EXPECT_EQ(b[3], 0); }},
        {"read three keys", 0, 0x0C, concat({3}, u16s({1, 2, 3})), 0, 4 + 3 * 5,
         [](const Bytes& b) {
             EXPECT_EQ(field<uint16_t>(b, 4), 1);
             EXPECT_EQ(field<uint16_t>(b, 6), 1);
             EXPECT_EQ(b[8], 0);
             EXPECT_EQ(field<uint16_t>(b, 9), 2);
             EXPECT_EQ(b[13], 0);  // non-repetitive
             EXPECT_EQ(field<uint16_t>(b, 14), 3);
             EXPECT_EQ(b[18], 4);
         }},
        {"reset the slot", 0, 0x0D, concat({1, 1}, u16s({3})), 0, 4},
        {"read the slot back", 0, 0x0C, concat({1}, u16s({3})), 0, 9,
         [](const Bytes& b) { EXPECT_EQ(b[8], 1); }},
        {"reset all, as the SDK packs it", 0, 0x0D, {0, 0, 0, 0}, 0, 4},
        {"read high sensitivity back", 0, 0x0C, concat({1}, u16s({1})), 0, 9,
         [](const Bytes& b) { EXPECT_EQ(b[8], 1); }},
        {"write an unknown key", 0, 0x0B, kv(9, 1), 1, 4,
         [](const Bytes& b) { EXPECT_EQ(field<uint16_t>(b, 1), 9); EXPECT_EQ(b[3], 1); },
         "commands_refused"},
        {"write scan pattern 3", 0, 0x0B, kv(2, 3), 1, 4,
         [](const Bytes& b) { EXPECT_EQ(field<uint16_t>(b, 1), 2); EXPECT_EQ(b[3], 4); },
         "commands_refused"},
        {"write a value longer than it says", 0, 0x0B, concat(u16s({2, 5}), {1}), 1, 4,
         [](const Bytes& b) { EXPECT_EQ(b[3], 5); }, "commands_bad_length"},
        {"read with a count that does not match", 0, 0x0C, concat({2}, u16s({1})), 1, 4,
         [](const Bytes& b) { EXPECT_EQ(b[3], 7); }, "commands_bad_length"},
        {"read an unknown key", 0, 0x0C, concat({1}, u16s({42})), 1, 4,
         [](const Bytes& b) { EXPECT_EQ(field<uint16_t>(b, 1), 42); EXPECT_EQ(b[3], 1); },
         "commands_refused"},
        {"set mode standby", 1, 0x00, {3}, 0, 1},
        {"set mode normal", 1, 0x00, {1}, 0, 1},
        {"set mode 9", 1, 0x00, {9}, 1, 1, nullptr, "commands_refused"},
        {"write extrinsic", 1, 0x01, extrinsic, 0, 1},
        {"read extrinsic", 1, 0x02, {}, 0, 25,
         [&](const Bytes& b) { EXPECT_EQ(Bytes(b.begin() + 1, b.end()), extrinsic); }},
        {"rain/fog: Mid-40 only", 1, 0x03, {1}, 1, 1, nullptr, "commands_unsupported"},
        {"fan on/off: not on the Avia", 1, 0x04, {1}, 1, 1, nullptr, "commands_unsupported"},
        {"fan state: not on the Avia", 1, 0x05, {}, 1, 1, nullptr, "commands_unsupported"},
        {"set return mode dual", 1, 0x06, {2}, 0, 1},
        {"get return mode", 1, 0x07, {}, 0, 2, [](const Bytes& b) { EXPECT_EQ(b[1], 2); }},
        {"set IMU push 200 Hz", 1, 0x08, {1}, 0, 1},
        {"get IMU push frequency", 1, 0x09, {}, 0, 2, [](const Bytes& b) { EXPECT_EQ(b[1], 1); }},
        {"update UTC time", 1, 0x0A, utc, 0, 1},
        {"UTC in month 13", 1, 0x0A, {26, 13, 1, 0, 0, 0, 0, 0}, 1, 1, nullptr, "commands_refused"},
        // Wrong lengths keep the command's reply length, fields zero.
        {"heartbeat with a payload", 0, 0x03, {1}, 1, 7,
         [](const Bytes& b) { EXPECT_EQ(Bytes(b.begin() + 1, b.end()), Bytes(6, 0)); }, "commands_bad_length"},
        {"get IP with a payload", 0, 0x09, {0, 0}, 1, 14, nullptr, "commands_bad_length"},
        {"Mid-40's 5-byte set IP", 0, 0x08, {1, 127, 0, 0, 9}, 1, 1, nullptr, "commands_bad_length"},
        {"extrinsic one byte short", 1, 0x01, Bytes(23, 0), 1, 1, nullptr, "commands_bad_length"},
        {"read extrinsic with a payload", 1, 0x02, {0}, 1, 25, nullptr, "commands_bad_length"},
        {"reboot without its delay", 0, 0x0A, {}, 1, 1, nullptr, "commands_bad_length"},
        {"return mode without a value", 1, 0x06, {}, 1, 1, nullptr, "commands_bad_length"},
        // Not SDK 1, or not a LiDAR's.
        {"general id 0x30", 0, 0x30, {}, 1, 1, nullptr, "commands_unknown"},
        {"LiDAR id 0x1F", 1, 0x1F, {1, 2, 3}, 1, 1, nullptr, "commands_unknown"},
        {"command set 7", 7, 0x00, {}, 1, 1, nullptr, "commands_unknown"},
        {"hub set on a LiDAR", 2, 0x00, {}, 1, 1, nullptr, "commands_unsupported"},
        {"a host-side broadcast", 0, 0x00, {}, 1, 1, nullptr, "commands_unknown"},
    };

    std::map<std::string, uint64_t> expectedFailures;
    std::set<std::pair<int, int>> covered;
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        const auto before = avia->counters();
        const auto ack = host.request(c.set, c.id, c.payload);
        ASSERT_TRUE(ack) << "no reply";
        EXPECT_EQ(ack->commandSet, c.set);
        EXPECT_EQ(ack->commandId, c.id);
        ASSERT_EQ(ack->payload.size(), c.length);
        EXPECT_EQ(ack->payload[0], c.ret);
        if (c.check) c.check(ack->payload);
        if (c.counter) {
            EXPECT_EQ(avia->counters().at(c.counter), before.at(c.counter) + 1);
        }
        covered.insert({c.set, c.id});
    }
    // Every command the simulator knows was driven at least once (the handshake above).
    covered.insert({0, general::kHandshake});
    covered.insert({0, general::kDisconnect});
    covered.insert({0, general::kReboot});
    for (const auto& command : sim::aviaCommands())
        EXPECT_TRUE(covered.count({command.set, command.id})) << command.name << " is not in the table";

    // Disconnect answers, then the device serves nobody until the next handshake.
    const auto bye = host.request(0, general::kDisconnect, {});
    ASSERT_TRUE(bye);
    EXPECT_EQ(bye->payload, Bytes{0});
    EXPECT_FALSE(avia->hostConnected());
}

TEST_F(SimAviaCommands, SetModeChangesTheWorkStateAndStopsTheData) {
    ASSERT_NO_FATAL_FAILURE(connect(1));
    auto& host = *host_;
    ASSERT_EQ(host.request(0, general::kSampling, {1})->payload, Bytes{0});
    EXPECT_GT(host.collectData(200ms).size(), 300u);  // 2 500 packets a second

    for (const uint8_t mode : {uint8_t{2}, uint8_t{3}}) {
        ASSERT_EQ(host.request(1, lidar::kSetMode, {mode})->payload, Bytes{0});
        EXPECT_EQ(static_cast<uint8_t>(host.heartbeat()->state), mode);
        host.collectData(50ms);  // what was in flight
        EXPECT_EQ(host.collectData(200ms).size(), 0u) << "mode " << int(mode) << " measures nothing";
        // A device not in the normal state refuses to start sampling.
        EXPECT_EQ(host.request(0, general::kSampling, {1})->payload, Bytes{1});
    }
    // Back to normal, the motor spins up (initialising, with progress) and data resumes.
    ASSERT_EQ(host.request(1, lidar::kSetMode, {1})->payload, Bytes{0});
    const auto beat = host.heartbeat();
    EXPECT_EQ(beat->state, WorkState::Initialising);
    EXPECT_LT(beat->progressOrStatus, 100u);
    ASSERT_TRUE(host.waitForState(WorkState::Normal, 2s));
    EXPECT_GT(host.collectData(200ms).size(), 300u);
}

TEST_F(SimAviaCommands, RepetitiveScanPatternKeepsToItsLine) {
    ASSERT_NO_FATAL_FAILURE(connect(2));
    auto& host = *host_;
    ASSERT_EQ(host.request(0, general::kSampling, {1})->payload, Bytes{0});
    const auto elevationSpan = [&] {
        std::vector<PacketPoint> points;
        host.collectData(50ms);
        host.collectData(300ms, &points);
        double lo = 90, hi = -90;
        for (const auto& p : points) {
            const double e = std::atan2(p.z, std::hypot(p.x, p.y)) * 180 / M_PI;
            lo = std::min(lo, e), hi = std::max(hi, e);
        }
        return hi - lo;
    };
    EXPECT_GT(elevationSpan(), 40.0);  // the rosette over 77.2°
    ASSERT_EQ(host.request(0, general::kWriteConfig, concat(u16s({2, 1}), {1}))->payload[0], 0);
    EXPECT_LE(elevationSpan(), 5.0);  // the line over 4.5° (mm rounding at close range adds a little)
}

TEST_F(SimAviaCommands, UtcSyncMovesThePointStampsToTheTimeItNames) {
    ASSERT_NO_FATAL_FAILURE(connect(3, "pps"));  // a PPS on every whole second of rig time
    auto& host = *host_;
    ASSERT_EQ(host.request(0, general::kSampling, {1})->payload, Bytes{0});
    auto before = host.collectData(100ms);
    ASSERT_FALSE(before.empty());
    EXPECT_EQ(before.back().timestampType, TimestampType::Pps);

    // Name the last PPS edge one hour and a quarter second later than rig time, well clear of
    // the next edge, which the command must not straddle.
    const auto intoSecond = [] { return core::rigNow().nanoseconds() % 1'000'000'000; };
    while (intoSecond() < 100'000'000 || intoSecond() > 700'000'000) std::this_thread::sleep_for(5ms);
    const int64_t now = core::rigNow().nanoseconds();
    const int64_t edge = now - now % 1'000'000'000;
    const int64_t named = edge + 3600'250'000'000LL;
    std::array<uint8_t, 8> raw;
    encodeUtcTimestamp(named, raw);
    const auto ack = host.request(1, lidar::kUtcTime, Bytes(raw.begin(), raw.end()));
    ASSERT_TRUE(ack);
    ASSERT_EQ(ack->payload, Bytes{0});
    ASSERT_LT(core::rigNow().nanoseconds() - edge, 1'000'000'000);

    host.collectData(20ms);
    std::vector<int64_t> arrivals;
    const auto after = host.collectData(1500ms, nullptr, &arrivals);  // across the next PPS edge too
    ASSERT_GT(after.size(), 1000u);
    for (size_t i : {size_t{0}, after.size() / 2, after.size() - 1}) {
        const auto& h = after[i];
        ASSERT_EQ(h.timestampType, TimestampType::Gps);
        EXPECT_EQ(StatusWord::decode(h.statusWord).timeSync, TimeSyncSource::Gps);
        int64_t deviceNs = 0;
        ASSERT_TRUE(deviceTimeNs(h, deviceNs));
        // The stamps run 3600.25 s ahead of the rig, less the packet's time on the way.
        EXPECT_NEAR((deviceNs - arrivals[i]) * 1e-9, 3600.25, 0.03) << "packet " << i;
    }
    int64_t first = 0, last = 0;
    ASSERT_TRUE(deviceTimeNs(after.front(), first));
    ASSERT_TRUE(deviceTimeNs(after.back(), last));
    EXPECT_NEAR((last - first) * 1e-9, 1.5, 0.1) << "the device counts on across PPS edges";
}

TEST_F(SimAviaCommands, RebootDropsTheHostAndComesBackOnTheStoredIp) {
    ASSERT_NO_FATAL_FAILURE(connect(4));
    auto& avia = avia_;
    auto& host = *host_;
    const Addresses& a = addresses_;
    const uint32_t moved = a.device + 1;
    Bytes setIp = {1, 127, 0, 0, static_cast<uint8_t>(moved & 0xFF), 255, 0, 0, 0, 127, 0, 0, 1};
    ASSERT_EQ(host.request(0, general::kSetIp, setIp)->payload, Bytes{0});
    ASSERT_EQ(host.request(1, lidar::kSetReturnMode, {2})->payload, Bytes{0});
    Bytes extrinsic(24, 0);
    extrinsic[12] = 7;  // x = 7 mm
    ASSERT_EQ(host.request(1, lidar::kWriteExtrinsic, extrinsic)->payload, Bytes{0});
    Bytes delay;
    put<uint16_t>(delay, 100);
    ASSERT_EQ(host.request(0, general::kReboot, delay)->payload, Bytes{0});

    std::this_thread::sleep_for(150ms);
    EXPECT_FALSE(host.heartbeat()) << "a rebooting device answers nothing";
    EXPECT_EQ(avia->counters().at("reboots"), 1u);
    const auto broadcasts = host.broadcastsWithin(1500ms);
    ASSERT_FALSE(broadcasts.empty()) << "it announces itself again";
    EXPECT_EQ(broadcasts.back(), moved) << "from the IP set before the reboot";

    host.retarget(moved);
    ASSERT_TRUE(host.handshake());
    EXPECT_EQ(host.heartbeat()->state, WorkState::Initialising);
    ASSERT_TRUE(host.waitForState(WorkState::Normal, 3s));
    EXPECT_EQ(host.request(1, lidar::kGetReturnMode, {})->payload, (Bytes{0, 0})) << "back to its power-up mode";
    EXPECT_EQ(host.request(1, lidar::kReadExtrinsic, {})->payload[13], 7) << "the extrinsic is kept";
    EXPECT_EQ(host.request(0, general::kGetIp, {})->payload[5], moved & 0xFF);
}

TEST_F(SimAviaCommands, PushesAbnormalStatusWhileTheStatusWordReportsAnError) {
    ASSERT_NO_FATAL_FAILURE(connect(5));
    auto& avia = avia_;
    auto& host = *host_;
    const auto listen = [&](std::chrono::milliseconds window) {
        host.messages.clear();
        const auto deadline = Clock::now() + window;
        while (Clock::now() < deadline) host.pump(10ms);
        return host.messages;
    };
    const auto keepAlive = [&] { (void)host.heartbeat(); };
    EXPECT_TRUE(listen(300ms).empty()) << "a healthy device pushes nothing";

    avia->setErrorState(true);
    const auto pushed = listen(550ms);
    keepAlive();
    ASSERT_GE(pushed.size(), 4u) << "pushed on the change, then at 10 Hz";
    EXPECT_LE(pushed.size(), 8u);
    for (const auto& m : pushed) {
        EXPECT_EQ(m.frame.commandSet, 0);
        EXPECT_EQ(m.frame.commandId, general::kAbnormalStatus);
        ASSERT_EQ(m.frame.payload.size(), 4u);
        const auto word = StatusWord::decode(field<uint32_t>(m.frame.payload, 0));
        EXPECT_EQ(word.system, 2);
        EXPECT_EQ(word.motor, 2);
    }
    avia->setErrorState(false);
    const auto recovered = listen(400ms);
    ASSERT_EQ(recovered.size(), 1u) << "one last push on the way back to normal";
    EXPECT_EQ(StatusWord::decode(field<uint32_t>(recovered[0].frame.payload, 0)).system, 0);
    EXPECT_EQ(avia->counters().at("abnormal_status_pushes"), pushed.size() + 1);
}

}  // namespace
}  // namespace livgm::drivers
