// libFuzzer target for the MCAP reader and `livgm log recover`: any bytes as a log file. The
// scan must end (at the damage, saying why) and never read past the file; recovery must write
// a file that the reader then finds complete, holding the messages it reported.
#include <cstdlib>
#include <string>

#include "fuzz_file.hpp"
#include "livgm/recorder/log_recovery.hpp"
#include "livgm/recorder/mcap_reader.hpp"

using namespace livgm::recorder;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string input = fuzzInputFile(data, size, ".mcap");
    uint64_t messages = 0;
    ScanCallbacks callbacks;
    callbacks.onMessage = [&](const MessageView& m) {
        ++messages;
        if (m.data.size() > size) std::abort();  // a message bigger than the file
    };
    const ScanReport scan = scanMcapFile(input, callbacks);
    if (scan.readableBytes > size || scan.messageCount != messages) std::abort();
    const std::string output = input + ".recovered";
    // Compression on this thread: two threads per input would take most of the run's time.
    const auto recovered = recoverLog(input, output, RecoveryOptions{.compressionThreads = 0});
    if (recovered.isOk() && recovered->written) {
        uint64_t again = 0;
        ScanCallbacks count;
        count.onMessage = [&](const MessageView&) { ++again; };
        const ScanReport check = scanMcapFile(output, count);
        if (check.health != FileHealth::Complete || again != recovered->messages) std::abort();
    }
    std::remove(output.c_str());
    return 0;
}
