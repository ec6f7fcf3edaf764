// SPDX-License-Identifier: MIT
// JsonWriter: builds indented JSON for files a person also reads (session.json, --json output).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace livgm::core {

class JsonWriter {
  public:
    // `oneLine`: no line breaks or indentation, and none at the end (JSON Lines output).
    explicit JsonWriter(bool oneLine = false) : oneLine_(oneLine) {}

    JsonWriter& beginObject();
    JsonWriter& endObject();
    JsonWriter& beginArray();
    JsonWriter& endArray();
    JsonWriter& key(std::string_view name);
    JsonWriter& value(std::string_view text);
    JsonWriter& value(const char* text) { return value(std::string_view(text)); }
    JsonWriter& value(int64_t number);
    JsonWriter& value(uint64_t number);
    JsonWriter& value(int number) { return value(static_cast<int64_t>(number)); }
    JsonWriter& value(double number);  // non-finite numbers become null
    JsonWriter& value(bool flag);
    JsonWriter& null();
    // A value that is already JSON, made by another JsonWriter: written as it is.
    JsonWriter& raw(std::string_view json);

    template <typename T>
    JsonWriter& field(std::string_view name, const T& v) {
        key(name);
        return value(v);
    }

    const std::string& str() const { return out_; }

  private:
    void beforeValue();
    void open(char bracket);
    void close(char bracket);
    std::string out_;
    std::vector<bool> empty_;  // per open container: nothing written yet
    bool afterKey_ = false;
    bool oneLine_ = false;
};

}  // namespace livgm::core
