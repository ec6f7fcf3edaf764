// SPDX-License-Identifier: MIT
// The fake GPIO chip behaves as the kernel does where the sync service can tell, and libgpiod's
// own reader decodes its events; the pulse train's schedule; the GPRMC sentence and the serial
// port on a pseudo-terminal.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <ctime>

#include "livgm/sync/fake_gpio_chip.hpp"
#include "livgm/sync/nmea.hpp"
#include "livgm/sync/pulse_train.hpp"
#include "livgm/sync/serial_port.hpp"

namespace livgm::sync {
namespace {

TEST(FakeGpioChip, EventsArriveAsKernelRecordsThatLibgpiodReads) {
    auto chip = std::make_shared<FakeGpioChip>("gpiochip9", 8);
    auto line = chip->requestEvents(3, EdgeSelection::Both, "test");
    ASSERT_TRUE(line.isOk()) << line.status().message();
    EXPECT_TRUE(chip->inject(3, Edge::Rising, 1234'567890123));
    EXPECT_TRUE(chip->inject(3, Edge::Falling, 1234'567990123));
    EXPECT_FALSE(chip->inject(4, Edge::Rising, 1));  // nobody watches line 4
    const auto events = readLineEvents(line.value()->fd());
    ASSERT_TRUE(events.isOk());
    ASSERT_EQ(events->size(), 2u);
    EXPECT_EQ((*events)[0].edge, Edge::Rising);
    EXPECT_EQ((*events)[0].kernelNs, 1234'567890123);
    EXPECT_EQ((*events)[1].edge, Edge::Falling);
    EXPECT_EQ((*events)[1].kernelNs, 1234'567990123);
    // Nothing waiting: an empty read, not an error.
    EXPECT_TRUE(readLineEvents(line.value()->fd())->empty());
}

TEST(FakeGpioChip, RefusesABusyLineAndAnOffsetPastTheChip) {
    auto chip = std::make_shared<FakeGpioChip>("gpiochip9", 8);
    auto a = chip->requestOutput(2, "a");
    ASSERT_TRUE(a.isOk());
    const auto busy = chip->requestEvents(2, EdgeSelection::Rising, "b");
    ASSERT_FALSE(busy.isOk());
    EXPECT_NE(busy.status().message().find("busy"), std::string::npos);
    const auto past = chip->requestOutput(8, "c");
    ASSERT_FALSE(past.isOk());
    EXPECT_NE(past.status().message().find("0 to 7"), std::string::npos);
    a.value().reset();  // released: free again
    EXPECT_TRUE(chip->requestEvents(2, EdgeSelection::Rising, "b").isOk());
}

TEST(FakeGpioChip, AnOutputWiredToAnInputDeliversItsEdgesOnly) {
    auto chip = std::make_shared<FakeGpioChip>("gpiochip9", 8);
    chip->wire(1, 5);
    auto in = chip->requestEvents(5, EdgeSelection::Rising, "in");
    auto out = chip->requestOutput(1, "out");
    ASSERT_TRUE(in.isOk() && out.isOk());
    ASSERT_TRUE(out.value()->set(true).isOk());
    ASSERT_TRUE(out.value()->set(true).isOk());  // no change, no edge
    ASSERT_TRUE(out.value()->set(false).isOk());  // a falling edge: not asked for
    ASSERT_TRUE(out.value()->set(true).isOk());
    pollfd p{in.value()->fd(), POLLIN, 0};
    ASSERT_EQ(poll(&p, 1, 100), 1);
    const auto events = readLineEvents(in.value()->fd());
    ASSERT_EQ(events->size(), 2u);
    const auto toggles = chip->toggles(1);
    ASSERT_EQ(toggles.size(), 4u);
    // The event carries the monotonic time of the toggle, as the kernel's would.
    EXPECT_EQ((*events)[0].kernelNs, toggles[0].monotonicNs);
    EXPECT_EQ((*events)[1].kernelNs, toggles[3].monotonicNs);
}

TEST(PulseTrain, RisingEdgesArePhaseLockedToWholeSeconds) {
    const PulseTrain ten({"camera_trigger", 0, 10, 1'000'000});
    const int64_t second = 1'797'000'000'000'000'000;
    const int64_t n = ten.firstEdgeAtOrAfter(second + 1);
    EXPECT_EQ(ten.risingEdge(n), second + 100'000'000);
    EXPECT_EQ(ten.risingEdge(n + 9), second + 1'000'000'000);
    EXPECT_EQ(ten.firstEdgeAtOrAfter(second), n - 1);
    // 30 Hz: a third of a nanosecond per edge is rounded per edge, never accumulated.
    const PulseTrain thirty({"camera_trigger", 0, 30, 1'000'000});
    const int64_t m = thirty.firstEdgeAtOrAfter(second);
    EXPECT_EQ(thirty.risingEdge(m), second);
    EXPECT_EQ(thirty.risingEdge(m + 1), second + 33'333'333);
    EXPECT_EQ(thirty.risingEdge(m + 2), second + 66'666'667);
    EXPECT_EQ(thirty.risingEdge(m + 30), second + 1'000'000'000);
    EXPECT_FALSE(validate({"camera_trigger", 0, 30, 40'000'000}).isOk());  // wider than its period
    EXPECT_FALSE(validate({"camera_trigger", 0, 0, 1'000}).isOk());
}

TEST(Gprmc, NamesTheSecondOfTheEdgeWithAValidChecksum) {
    // 2026-12-18T15:04:05.000Z
    const int64_t t = 1'797'606'245'000'000'000;
    const std::string s = gprmcSentence(t + 999'000'000);
    EXPECT_EQ(s.substr(0, 18), "$GPRMC,150405.00,A");
    EXPECT_NE(s.find(",181226,"), std::string::npos);
    ASSERT_GE(s.size(), 5u);
    EXPECT_EQ(s.substr(s.size() - 2), "\r\n");
    const size_t star = s.find('*');
    char hex[3];
    std::snprintf(hex, sizeof hex, "%02X", nmeaChecksum(s.substr(1, star - 1)));
    EXPECT_EQ(s.substr(star + 1, 2), hex);
}

TEST(SerialPort, WritesSentencesToATtyAt9600Baud8N1) {
    int master = -1, slave = -1;
    char name[128];
    ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
    auto port = SerialPort::open({name, 9600});
    ASSERT_TRUE(port.isOk()) << port.status().message();
    const std::string sentence = gprmcSentence(1'797'606'245'000'000'000);
    ASSERT_TRUE(port->write(sentence).isOk());
    std::string got;
    char buffer[256];
    pollfd p{master, POLLIN, 0};
    while (got.size() < sentence.size() && poll(&p, 1, 500) == 1) {
        const ssize_t n = read(master, buffer, sizeof buffer);
        if (n <= 0) break;
        got.append(buffer, static_cast<size_t>(n));
    }
    EXPECT_EQ(got, sentence);  // raw mode: no CR/LF translation
    termios tio{};
    ASSERT_EQ(tcgetattr(slave, &tio), 0);
    EXPECT_EQ(cfgetospeed(&tio), B9600);
    EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
    EXPECT_EQ(tio.c_cflag & (PARENB | CSTOPB), 0u);
    close(master);
    close(slave);

    EXPECT_FALSE(SerialPort::open({"/dev/ttyNOSUCH", 9600}).isOk());
    const auto notTty = SerialPort::open({"/dev/null", 9600});
    ASSERT_FALSE(notTty.isOk());
    EXPECT_NE(notTty.status().message().find("not a serial port"), std::string::npos);
    EXPECT_FALSE(SerialPort::open({name, 12345}).isOk());
}

}  // namespace
}  // namespace livgm::sync
