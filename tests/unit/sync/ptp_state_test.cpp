// SPDX-License-Identifier: MIT
// What pmc prints (linuxptp 3.1.1, captured from ptp4l on a veth pair) read into the PTP state
// syncd publishes; the live exchange with ptp4l is tests/integration/ptp_supervision.sh.
#include <gtest/gtest.h>

#include "livgm/sync/ptp_monitor.hpp"

namespace livgm::sync {
namespace {

const char* kSlave = R"(sending: GET PORT_DATA_SET
sending: GET TIME_STATUS_NP
sending: GET CURRENT_DATA_SET
	2ad463.fffe.6f84dc-1 seq 0 RESPONSE MANAGEMENT PORT_DATA_SET 
		portIdentity            2ad463.fffe.6f84dc-1
		portState               UNCALIBRATED
		logMinDelayReqInterval  0
		peerMeanPathDelay       0
	2ad463.fffe.6f84dc-0 seq 1 RESPONSE MANAGEMENT TIME_STATUS_NP 
		master_offset              224
		gmPresent                  true
		gmIdentity                 06b010.fffe.98b081
	2ad463.fffe.6f84dc-0 seq 2 RESPONSE MANAGEMENT CURRENT_DATA_SET 
		stepsRemoved     1
		offsetFromMaster 224.0
		meanPathDelay    2822.0
)";

TEST(PtpState, ReadsPortStateOffsetAndPathDelay) {
    const auto s = parsePmcOutput(kSlave, 100'000);
    EXPECT_TRUE(s.reachable);
    EXPECT_EQ(s.portState, "UNCALIBRATED");
    EXPECT_TRUE(s.masterPresent);
    EXPECT_EQ(s.grandmaster, "06b010.fffe.98b081");
    EXPECT_EQ(s.offsetNs, 224);
    EXPECT_EQ(s.pathDelayNs, 2822);
    EXPECT_EQ(s.stepsRemoved, 1u);
    EXPECT_TRUE(s.problem.empty()) << s.problem;
}

TEST(PtpState, SaysWhatIsWrong) {
    EXPECT_NE(parsePmcOutput("", 100'000).problem.find("does not answer"), std::string::npos);
    std::string lost = kSlave;
    lost.replace(lost.find("gmPresent                  true"), 31, "gmPresent                  false");
    EXPECT_NE(parsePmcOutput(lost, 100'000).problem.find("no PTP master"), std::string::npos);
    EXPECT_NE(parsePmcOutput(kSlave, 100).problem.find("off its master"), std::string::npos);
    EXPECT_FALSE(PtpMonitor::validate({"/var/run/ptp4l; rm -rf /", "pmc", 1}).isOk());
}

}  // namespace
}  // namespace livgm::sync
