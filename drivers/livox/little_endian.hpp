// SPDX-License-Identifier: MIT
// Little-endian fields of Livox SDK 1 frames and packets. The wire and every host we build for
// are little-endian, so a field is its bytes in memory order.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

namespace livgm::drivers::livox {

template <typename T>
void appendLittleEndian(std::vector<uint8_t>& out, T value) {
    uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.insert(out.end(), bytes, bytes + sizeof(T));
}

// `from` must hold sizeof(T) bytes.
template <typename T>
T readLittleEndian(const uint8_t* from) {
    T value;
    std::memcpy(&value, from, sizeof(T));
    return value;
}

}  // namespace livgm::drivers::livox
