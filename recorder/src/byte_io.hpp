// SPDX-License-Identifier: MIT
// Little-endian record building and bounds-checked parsing for the MCAP code.
#pragma once

#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace livgm::recorder {

class ByteWriter {
  public:
    explicit ByteWriter(std::vector<uint8_t>& out) : out_(out) {}

    template <typename T>
    void put(T value) {
        static_assert(std::is_integral_v<T>);
        for (size_t i = 0; i < sizeof(T); ++i)
            out_.push_back(static_cast<uint8_t>(value >> (8 * i)));
    }
    void bytes(std::span<const uint8_t> data) { out_.insert(out_.end(), data.begin(), data.end()); }
    void string(const std::string& s) {
        put<uint32_t>(static_cast<uint32_t>(s.size()));
        out_.insert(out_.end(), s.begin(), s.end());
    }
    // Map<String,String>: a u32 byte length of the body, then key/value pairs.
    void stringMap(const std::map<std::string, std::string>& map) {
        const size_t at = reserveLength();
        for (const auto& [k, v] : map) string(k), string(v);
        patchLength(at);
    }
    template <typename K>
    void u64Map(const std::map<K, uint64_t>& map) {
        const size_t at = reserveLength();
        for (const auto& [k, v] : map) put<K>(k), put<uint64_t>(v);
        patchLength(at);
    }
    size_t reserveLength() {
        put<uint32_t>(0);
        return out_.size();
    }
    void patchLength(size_t bodyStart) {
        const auto length = static_cast<uint32_t>(out_.size() - bodyStart);
        for (size_t i = 0; i < 4; ++i)
            out_[bodyStart - 4 + i] = static_cast<uint8_t>(length >> (8 * i));
    }

  private:
    std::vector<uint8_t>& out_;
};

// Every read checks the remaining length; after a failed read ok() is false and all further
// reads return zeros, so parsers check once at the end.
class ByteReader {
  public:
    explicit ByteReader(std::span<const uint8_t> data) : data_(data) {}

    template <typename T>
    T get() {
        static_assert(std::is_integral_v<T>);
        if (!take(sizeof(T))) return T{};
        T value{};
        for (size_t i = 0; i < sizeof(T); ++i)
            value |= static_cast<T>(static_cast<T>(data_[pos_ - sizeof(T) + i]) << (8 * i));
        return value;
    }
    std::span<const uint8_t> bytes(uint64_t n) {
        if (!take(n)) return {};
        return data_.subspan(pos_ - n, n);
    }
    std::string string() {
        const auto n = get<uint32_t>();
        const auto b = bytes(n);
        return std::string(b.begin(), b.end());
    }
    std::map<std::string, std::string> stringMap() {
        std::map<std::string, std::string> map;
        ByteReader body(bytes(get<uint32_t>()));
        while (ok_ && body.ok_ && body.remaining() > 0) {
            std::string k = body.string();
            map[k] = body.string();
        }
        ok_ = ok_ && body.ok_;
        return map;
    }
    template <typename K>
    std::map<K, uint64_t> u64Map() {
        std::map<K, uint64_t> map;
        ByteReader body(bytes(get<uint32_t>()));
        while (ok_ && body.ok_ && body.remaining() > 0) {
            const K k = body.get<K>();
            map[k] = body.get<uint64_t>();
        }
        ok_ = ok_ && body.ok_;
        return map;
    }
    std::span<const uint8_t> rest() { return bytes(remaining()); }

    bool ok() const { return ok_; }
    size_t remaining() const { return data_.size() - pos_; }
    size_t position() const { return pos_; }

  private:
    bool take(uint64_t n) {
        if (!ok_ || n > remaining()) {
            ok_ = false;
            return false;
        }
        pos_ += n;
        return true;
    }
    std::span<const uint8_t> data_;
    size_t pos_ = 0;
    bool ok_ = true;
};

}  // namespace livgm::recorder
