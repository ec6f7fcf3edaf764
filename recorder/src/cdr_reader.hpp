// SPDX-License-Identifier: MIT
// CdrReader: reads what CdrWriter writes (XCDR1, little-endian), refusing to read past the end.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>

namespace livgm::recorder {

class CdrReader {
  public:
    // Checks the 4-byte encapsulation header: only CDR little-endian is accepted.
    explicit CdrReader(std::span<const uint8_t> data);

    template <typename T>
    T get() {
        static_assert(std::is_arithmetic_v<T>);
        align(sizeof(T));
        T value{};
        if (!take(sizeof(T))) return value;
        std::memcpy(&value, data_.data() + pos_ - sizeof(T), sizeof(T));
        return value;
    }
    std::string string();
    // A u32 count, then that many raw bytes (uint8[]); empty and !ok() past the end.
    std::span<const uint8_t> byteSequence();
    template <typename T>
    void fixedArray(T* out, size_t n) {
        for (size_t i = 0; i < n; ++i) out[i] = get<T>();
    }
    bool ok() const { return ok_; }

  private:
    void align(size_t n);
    bool take(size_t n);
    std::span<const uint8_t> data_;
    size_t pos_ = 4;
    bool ok_ = true;
};

}  // namespace livgm::recorder
