// SPDX-License-Identifier: MIT
#include "cdr_reader.hpp"

namespace livgm::recorder {

CdrReader::CdrReader(std::span<const uint8_t> data) : data_(data) {
    ok_ = data.size() >= 4 && data[0] == 0x00 && data[1] == 0x01;
}

void CdrReader::align(size_t n) {
    while (ok_ && (pos_ - 4) % n != 0) take(1);
}

bool CdrReader::take(size_t n) {
    if (!ok_ || n > data_.size() - pos_) return ok_ = false;
    pos_ += n;
    return true;
}

std::span<const uint8_t> CdrReader::byteSequence() {
    const auto n = get<uint32_t>();
    if (!take(n)) return {};
    return data_.subspan(pos_ - n, n);
}

std::string CdrReader::string() {
    const auto length = get<uint32_t>();
    if (length == 0 || !take(length)) {
        ok_ = false;
        return {};
    }
    // The length counts the terminating NUL.
    return std::string(reinterpret_cast<const char*>(data_.data() + pos_ - length), length - 1);
}

}  // namespace livgm::recorder
