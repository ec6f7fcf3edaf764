// libFuzzer target for the rig description reader: any text as a rig file. It either returns
// a rig or an InvalidInput error that names the file; nothing else may come out of it.
#include <cstdlib>
#include <string>

#include "livgm/core/rig_description.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const auto rig = livgm::core::parseRigDescription(text, "fuzz.yaml");
    if (rig.isOk()) {
        if (rig->lidars.empty() && rig->imus.empty() && rig->cameras.empty()) std::abort();
    } else if (rig.status().code() != livgm::core::StatusCode::InvalidInput ||
               rig.status().message().find("fuzz.yaml") == std::string::npos) {
        std::abort();
    }
    return 0;
}
