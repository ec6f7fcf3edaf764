#include "livgm/recorder/recorder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <thread>

#include "faulty_file.hpp"
#include "livgm/recorder/log_summary.hpp"
#include "livgm/recorder/service_notifier.hpp"
#include "notify_socket.hpp"
#include "test_log.hpp"

namespace livgm::recorder {
namespace {

std::string tempSessionDir() {
    const auto dir = std::filesystem::path(testing::tempPath("unused")).parent_path() / "session";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

core::Message imuAt(int64_t ns) {
    auto imu = std::make_shared<core::Imu>();
    imu->header.stamp = core::Stamp::fromNanoseconds(ns);
    imu->header.receiveTime = imu->header.stamp + std::chrono::microseconds(300);
    return {"/livox/imu", std::move(imu)};
}

core::Message cloudAt(int64_t ns, int points) {
    auto cloud = std::make_shared<core::PointCloud>();
    cloud->header.stamp = core::Stamp::fromNanoseconds(ns);
    cloud->header.receiveTime = cloud->header.stamp;
    cloud->points.resize(points);
    return {"/livox/lidar", std::move(cloud)};
}

// 200 Hz IMU and a 10 Hz cloud, starting at 5 s.
void publishRig(core::Bus& bus, int imuSamples, int pointsPerCloud) {
    for (int i = 0; i < imuSamples; ++i) {
        const int64_t t = 5'000'000'000 + int64_t{i} * 5'000'000;
        bus.publish(imuAt(t));
        if (i % 20 == 0) bus.publish(cloudAt(t, pointsPerCloud));
    }
}

// Per topic, the sequence numbers found in `files`, in file order.
std::map<std::string, std::vector<uint32_t>> sequencesIn(const std::string& dir,
                                                         const std::vector<std::string>& files) {
    std::map<std::string, std::vector<uint32_t>> sequences;
    for (const auto& name : files) {
        std::map<uint16_t, std::string> topics;
        ScanCallbacks callbacks;
        callbacks.onChannel = [&](const ChannelRecord& c) { topics[c.id] = c.topic; };
        callbacks.onMessage = [&](const MessageView& m) {
            sequences[topics[m.channelId]].push_back(m.sequence);
        };
        const auto report = scanMcapFile(dir + "/" + name, callbacks);
        EXPECT_EQ(report.health, FileHealth::Complete) << name << ": " << report.detail;
    }
    return sequences;
}

void expectUnbroken(const std::vector<uint32_t>& sequence, size_t count) {
    ASSERT_EQ(sequence.size(), count);
    for (size_t i = 0; i < sequence.size(); ++i) ASSERT_EQ(sequence[i], i) << "at " << i;
}

// A started recorder on a disk the test can make hang, with small chunks so that a few
// messages reach the disk.
core::Result<std::unique_ptr<Recorder>> startOnHangableDisk(testing::DiskFaults& disk,
                                                            core::Bus& bus, size_t queue) {
    RecorderOptions options;
    options.directory = tempSessionDir();
    options.openFile = testing::openOnFaultyDisk(disk);
    options.mcap.chunkSize = 10'000;
    auto recorder = Recorder::open(options, bus.subscribe("recorder", queue));
    if (recorder.isOk()) recorder.value()->start();
    return recorder;
}

}  // namespace

TEST(Recorder, WritesEveryBusMessageWithItsTimesAndSchema) {
    core::Bus bus;
    RecorderOptions options;
    options.directory = tempSessionDir();
    auto recorder = Recorder::open(options, bus.subscribe("recorder", 1000));
    ASSERT_TRUE(recorder.isOk()) << recorder.status().message();
    recorder.value()->start();
    publishRig(bus, 50, 100);
    bus.close();
    ASSERT_TRUE(recorder.value()->finish().isOk());
    const auto counters = recorder.value()->counters();
    EXPECT_EQ(counters.messagesWritten, 53u);
    EXPECT_EQ(counters.messagesLost, 0u);
    EXPECT_EQ(counters.files, std::vector<std::string>{"log_000.mcap"});
    EXPECT_EQ(counters.topics.at("/livox/lidar").schema, "sensor_msgs/msg/PointCloud2");
    EXPECT_EQ(counters.fileBytes, std::filesystem::file_size(options.directory + "/log_000.mcap"));

    ScanCallbacks callbacks;
    std::map<uint16_t, std::string> topics;
    callbacks.onChannel = [&](const ChannelRecord& c) {
        topics[c.id] = c.topic;
        EXPECT_EQ(c.messageEncoding, "cdr");
        EXPECT_NE(c.metadata.at("offered_qos_profiles").find("reliability"), std::string::npos);
    };
    uint64_t first = 0, firstLog = 0;
    int imuCount = 0;
    callbacks.onMessage = [&](const MessageView& m) {
        if (topics[m.channelId] != "/livox/imu") return;
        if (imuCount++ == 0) first = m.publishTime, firstLog = m.logTime;
        EXPECT_EQ(m.data.size(), 316u);  // empty frame_id
    };
    const auto report = scanMcapFile(options.directory + "/log_000.mcap", callbacks);
    EXPECT_EQ(report.health, FileHealth::Complete);
    EXPECT_EQ(imuCount, 50);
    EXPECT_EQ(first, 5'000'000'000u);     // publishTime = measurement time
    EXPECT_EQ(firstLog, 5'000'300'000u);  // logTime = receive time
}

TEST(Recorder, AnOpenFailureIsReportedNotThrown) {
    core::Bus bus;
    RecorderOptions options;
    options.directory = "/nonexistent-dir";
    auto recorder = Recorder::open(options, bus.subscribe("recorder", 10));
    ASSERT_FALSE(recorder.isOk());
    EXPECT_NE(recorder.status().message().find("cannot create /nonexistent-dir/log_000.mcap"),
              std::string::npos);
}

TEST(Recorder, EveryFileCarriesTheMetadataRecords) {
    core::Bus bus;
    RecorderOptions options;
    options.directory = tempSessionDir();
    options.maxFileDuration = std::chrono::milliseconds(500);
    options.metadata = {{"rig", {{"name", "sim"}, {"yaml", "name: sim\n"}}},
                        {"software", {{"version", "1.2.3"}}}};
    // What the bus refused in front of the recorder: it grows while the session runs.
    uint64_t cameraDrops = 0;
    options.queueDrops = [&cameraDrops] {
        return std::map<std::string, uint64_t>{{"/camera/image_raw", cameraDrops += 5}};
    };
    auto recorder = Recorder::open(options, bus.subscribe("recorder", 1000));
    ASSERT_TRUE(recorder.isOk());
    recorder.value()->start();
    publishRig(bus, 400, 10);  // 2 s of data: four files
    bus.close();
    ASSERT_TRUE(recorder.value()->finish().isOk());
    const auto files = recorder.value()->counters().files;
    ASSERT_EQ(files.size(), 4u);
    for (const auto& name : files) {
        std::vector<MetadataRecord> found;
        ScanCallbacks callbacks;
        callbacks.onMetadata = [&](const MetadataRecord& m) { found.push_back(m); };
        const auto report = scanMcapFile(options.directory + "/" + name, callbacks);
        ASSERT_EQ(found.size(), 3u) << name;
        EXPECT_EQ(found[0].name, "rig");
        EXPECT_EQ(found[0].metadata.at("yaml"), "name: sim\n");
        EXPECT_EQ(found[1].metadata.at("version"), "1.2.3");
        ASSERT_TRUE(report.statistics.has_value());
        EXPECT_EQ(report.statistics->metadataCount, 3u);
        // The file ends with the drops so far: every topic it holds, and the ones refused.
        EXPECT_EQ(found[2].name, "drops");
        EXPECT_EQ(found[2].metadata.at("/livox/imu"), "0");
        EXPECT_EQ(found[2].metadata.at("messages_lost"), "0");
    }
    const auto last = summarizeLog(options.directory + "/" + files.back());
    ASSERT_TRUE(last.hasDropRecord);
    EXPECT_EQ(last.drops.at("/camera/image_raw"), "20");  // the fourth close: 4 x 5
}

TEST(Recorder, SplitsBySizeWithoutLosingOrRepeatingAMessage) {
    core::Bus bus;
    RecorderOptions options;
    options.directory = tempSessionDir();
    options.maxFileBytes = 200'000;
    options.mcap.chunkSize = 50'000;
    options.mcap.compression = Compression::None;  // so that file sizes follow the data
    auto recorder = Recorder::open(options, bus.subscribe("recorder", 100000));
    ASSERT_TRUE(recorder.isOk());
    recorder.value()->start();
    publishRig(bus, 2000, 500);  // 100 clouds of 11 kB: about 1.3 MB
    bus.close();
    ASSERT_TRUE(recorder.value()->finish().isOk());
    const auto counters = recorder.value()->counters();
    EXPECT_GE(counters.files.size(), 5u);
    uint64_t bytes = 0;
    for (const auto& name : counters.files) {
        const auto size = std::filesystem::file_size(options.directory + "/" + name);
        bytes += size;
        // A file is closed at the first message past the limit, so it overshoots by at most a
        // chunk.
        EXPECT_LT(size, options.maxFileBytes + options.mcap.chunkSize + 20'000) << name;
    }
    EXPECT_EQ(bytes, counters.fileBytes);
    const auto sequences = sequencesIn(options.directory, counters.files);
    expectUnbroken(sequences.at("/livox/imu"), 2000);
    expectUnbroken(sequences.at("/livox/lidar"), 100);
}

TEST(Recorder, SplitsByDurationOfReceiveTime) {
    core::Bus bus;
    RecorderOptions options;
    options.directory = tempSessionDir();
    options.maxFileDuration = std::chrono::seconds(3);
    auto recorder = Recorder::open(options, bus.subscribe("recorder", 100000));
    ASSERT_TRUE(recorder.isOk());
    recorder.value()->start();
    publishRig(bus, 200 * 10, 10);  // 10 s
    bus.close();
    ASSERT_TRUE(recorder.value()->finish().isOk());
    const auto files = recorder.value()->counters().files;
    ASSERT_EQ(files.size(), 4u);  // 0-3 s, 3-6 s, 6-9 s, 9-10 s
    const auto sequences = sequencesIn(options.directory, files);
    expectUnbroken(sequences.at("/livox/imu"), 2000);
    const auto first = summarizeLog(options.directory + "/" + files[0]);
    uint64_t imuInFirst = 0;
    for (const auto& t : first.topics) imuInFirst += t.topic == "/livox/imu" ? t.messages : 0;
    EXPECT_EQ(imuInFirst, 600u);
}

// Records 2100 messages onto a 300 kB disk; the file must end complete and indexed.
void expectACleanStopOnAFullDisk(testing::DiskFaults& disk) {
    disk.capacityBytes = 300'000;
    core::Bus bus;
    RecorderOptions options;
    options.directory = tempSessionDir();
    options.mcap.chunkSize = 40'000;
    options.mcap.compression = Compression::None;
    options.openFile = testing::openOnFaultyDisk(disk);
    auto recorder = Recorder::open(options, bus.subscribe("recorder", 100000));
    ASSERT_TRUE(recorder.isOk());
    recorder.value()->start();
    publishRig(bus, 2000, 500);
    bus.close();
    const core::Status status = recorder.value()->finish();
    EXPECT_FALSE(status.isOk());
    const std::string why = recorder.value()->stopReason();
    EXPECT_NE(why.find("No space left on device"), std::string::npos) << why;
    EXPECT_NE(why.find("free space or record to another --out"), std::string::npos) << why;

    // The file is complete and indexed, and holds exactly what the counters say.
    const std::string path = options.directory + "/log_000.mcap";
    const auto back = testing::readBack(path);
    EXPECT_EQ(back.report.health, FileHealth::Complete) << back.report.detail;
    EXPECT_LE(std::filesystem::file_size(path), 300'000u);
    const auto counters = recorder.value()->counters();
    EXPECT_GT(counters.messagesWritten, 100u);
    EXPECT_EQ(back.messages.size(), counters.messagesWritten);
    ASSERT_TRUE(back.report.statistics.has_value());
    EXPECT_EQ(back.report.statistics->messageCount, counters.messagesWritten);
    // Nothing vanishes uncounted: written + lost = everything the recorder was given.
    EXPECT_EQ(counters.messagesWritten + counters.messagesLost, 2100u);
}

TEST(Recorder, ADiskThatFillsUpStopsTheRecordingCleanly) {
    testing::DiskFaults disk;
    expectACleanStopOnAFullDisk(disk);
}

// The failed chunk's space is gone before the summary is written (another writer on the disk
// took it): the room set aside for the summary still makes the file complete.
TEST(Recorder, AFullDiskWhoseFreedSpaceAnotherWriterTakesStillGetsACompleteLog) {
    testing::DiskFaults disk;
    disk.freedSpaceIsTaken = true;
    expectACleanStopOnAFullDisk(disk);
}

TEST(Recorder, RefusesToStartBelowTheFreeSpaceMinimum) {
    core::Bus bus;
    RecorderOptions options;
    options.directory = tempSessionDir();
    const auto free = freeDiskBytes(options.directory);
    ASSERT_TRUE(free.isOk());
    options.minFreeBytes = free.value() + 1'000'000'000'000ull;
    auto recorder = Recorder::open(options, bus.subscribe("recorder", 10));
    ASSERT_FALSE(recorder.isOk());
    EXPECT_NE(recorder.status().message().find("below the"), std::string::npos)
        << recorder.status().message();
}

TEST(Recorder, AHungDiskShowsAsAStallAndTheQueueStaysBounded) {
    testing::DiskFaults disk;
    core::Bus bus;
    auto recorder = startOnHangableDisk(disk, bus, 50);
    ASSERT_TRUE(recorder.isOk());
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    EXPECT_LT(recorder.value()->stalledFor(), std::chrono::milliseconds(150));
    disk.setHang(true);
    publishRig(bus, 400, 500);  // the first full chunk hangs in write()
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    EXPECT_GT(recorder.value()->stalledFor(), std::chrono::milliseconds(400));
    // The drivers were never held up: what did not fit was dropped and counted.
    const auto drops = bus.subscriberCounters().at(0);
    EXPECT_GT(drops.dropped, 0u);
    EXPECT_GT(drops.droppedByTopic.at("/livox/imu"), 0u);
    disk.setHang(false);
    // The writer goes on once the disk answers: within 2 s even on a loaded machine (300 ms was
    // 50 ms short under a fresh-clone ctest -j2).
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (recorder.value()->stalledFor() >= std::chrono::milliseconds(250) && std::chrono::steady_clock::now() < until) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_LT(recorder.value()->stalledFor(), std::chrono::milliseconds(250));
    bus.close();
    EXPECT_TRUE(recorder.value()->finish().isOk());
    EXPECT_EQ(recorder.value()->counters().messagesWritten + drops.dropped, 420u);
}

TEST(Recorder, SystemdHearsNoWatchdogWhileTheWriterIsStalled) {
    const std::string socketPath = testing::tempPath("notify.sock");
    testing::NotifySocket systemd(socketPath);
    ASSERT_TRUE(systemd.bound());
    ::setenv("NOTIFY_SOCKET", socketPath.c_str(), 1);
    ::setenv("WATCHDOG_USEC", "200000", 1);  // WatchdogSec=0.2: pings every 100 ms
    ServiceNotifier notifier;
    ASSERT_EQ(notifier.watchdogTimeout(), std::chrono::milliseconds(200));

    testing::DiskFaults disk;
    core::Bus bus;
    auto recorder = startOnHangableDisk(disk, bus, 1000);
    ASSERT_TRUE(recorder.isOk());
    // The supervising loop of `livgm record`: ping only while the writer comes round.
    std::atomic<bool> supervising{true};
    std::thread supervisor([&] {
        while (supervising) {
            notifier.tick(recorder.value()->stalledFor() < notifier.watchdogTimeout() / 2);
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
    });
    const auto healthy = systemd.receive(std::chrono::milliseconds(500));
    EXPECT_GE(testing::countContaining(healthy, "WATCHDOG=1"), 3u);

    disk.setHang(true);
    publishRig(bus, 40, 500);                               // the first full chunk hangs in write()
    (void)systemd.receive(std::chrono::milliseconds(200));  // the stall is being noticed
    const auto stalled = systemd.receive(std::chrono::milliseconds(600));
    EXPECT_EQ(testing::countContaining(stalled, "WATCHDOG=1"), 0u);

    disk.setHang(false);
    (void)systemd.receive(std::chrono::milliseconds(100));
    const auto recovered = systemd.receive(std::chrono::milliseconds(500));
    EXPECT_GE(testing::countContaining(recovered, "WATCHDOG=1"), 3u);
    supervising = false;
    supervisor.join();
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
    bus.close();
    EXPECT_TRUE(recorder.value()->finish().isOk());
}

}  // namespace livgm::recorder
