// SPDX-License-Identifier: MIT
// ConfigMap: strict reading of one YAML mapping. Every key is checked against what the reader
// asks for, so a typo, a wrong type, a missing value or an out-of-range number becomes an
// error naming the file, the line and the key, never a silent default.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace livgm::core {

// Thrown only inside config parsing; loaders turn it into a Status (DESIGN.md §8).
class ConfigError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

class ConfigMap {
  public:
    // `file` names the source in messages; `path` is where this mapping sits ("cameras[0]").
    ConfigMap(YAML::Node node, std::string file, std::string path);

    // Parses a whole file whose top level must be a mapping.
    static ConfigMap loadFile(const std::string& file);
    static ConfigMap loadString(const std::string& text, const std::string& name);

    bool has(const std::string& key) const;

    std::string requiredString(const std::string& key);
    std::string optionalString(const std::string& key, const std::string& fallback);
    // `allowed` lists the accepted spellings; anything else is an error that lists them.
    std::string requiredChoice(const std::string& key, const std::vector<std::string>& allowed);
    std::string optionalChoice(const std::string& key, const std::vector<std::string>& allowed,
                               const std::string& fallback);

    double requiredNumber(const std::string& key, double min, double max);
    double optionalNumber(const std::string& key, double min, double max, double fallback);
    int64_t requiredInteger(const std::string& key, int64_t min, int64_t max);
    int64_t optionalInteger(const std::string& key, int64_t min, int64_t max, int64_t fallback);
    bool optionalBool(const std::string& key, bool fallback);

    // A list of numbers of exactly `size` elements (size 0: any length).
    std::vector<double> requiredNumbers(const std::string& key, size_t size, double min,
                                        double max);
    std::vector<double> optionalNumbers(const std::string& key, size_t size, double min, double max,
                                        std::vector<double> fallback);

    // A list of strings of exactly `size` elements (size 0: any length).
    std::vector<std::string> optionalStrings(const std::string& key, size_t size,
                                             std::vector<std::string> fallback);

    ConfigMap requiredMap(const std::string& key);
    std::optional<ConfigMap> optionalMap(const std::string& key);
    // A list of mappings; an absent key gives an empty list.
    std::vector<ConfigMap> optionalMapList(const std::string& key);

    // Errors for every key present that no reader asked for. Call once everything is read.
    void finish() const;

    // An error about this mapping (or one of its keys), with file and line.
    [[noreturn]] void fail(const std::string& key, const std::string& what) const;

    const std::string& file() const { return file_; }
    const std::string& path() const { return path_; }

  private:
    YAML::Node valueOf(const std::string& key);
    std::string where(const YAML::Node& node) const;
    std::string keyPath(const std::string& key) const;
    double toNumber(const std::string& key, const YAML::Node& value, double min, double max);

    YAML::Node node_;
    std::string file_;
    std::string path_;
    std::set<std::string> used_;
};

}  // namespace livgm::core
