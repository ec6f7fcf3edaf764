// SPDX-License-Identifier: MIT
// CdrWriter: the OMG CDR (XCDR1) rules ROS 2 uses, little-endian. Alignment counts from the
// first byte after the 4-byte encapsulation header.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

namespace livgm::recorder {

class CdrWriter {
  public:
    explicit CdrWriter(size_t reserve = 64) {
        out_.reserve(reserve + 4);
        out_ = {0x00, 0x01, 0x00, 0x00};  // CDR_LE, no options
    }

    template <typename T>
    void put(T value) {
        static_assert(std::is_arithmetic_v<T>);
        align(sizeof(T));
        uint8_t bytes[sizeof(T)];
        std::memcpy(bytes, &value, sizeof(T));  // the rig and the format are both little-endian
        out_.insert(out_.end(), bytes, bytes + sizeof(T));
    }
    // u32 length including the terminating NUL, the bytes, the NUL.
    void string(const std::string& s) {
        put<uint32_t>(static_cast<uint32_t>(s.size() + 1));
        out_.insert(out_.end(), s.begin(), s.end());
        out_.push_back(0);
    }
    void byteSequence(std::span<const uint8_t> bytes) {
        put<uint32_t>(static_cast<uint32_t>(bytes.size()));
        out_.insert(out_.end(), bytes.begin(), bytes.end());
    }
    template <typename T>
    void fixedArray(std::span<const T> values) {
        for (T v : values) put<T>(v);
    }
    template <typename T>
    void sequence(std::span<const T> values) {
        put<uint32_t>(static_cast<uint32_t>(values.size()));
        fixedArray(values);
    }

    std::vector<uint8_t> take() { return std::move(out_); }

  private:
    void align(size_t n) {
        while ((out_.size() - 4) % n != 0) out_.push_back(0);
    }
    std::vector<uint8_t> out_;
};

}  // namespace livgm::recorder
