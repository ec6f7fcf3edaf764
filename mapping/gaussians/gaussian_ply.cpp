// SPDX-License-Identifier: MIT
#include "livgm/mapping/gaussians/gaussian_ply.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

namespace livgm::mapping::gaussians {

namespace {

using core::Result;
using core::Status;
using core::StatusCode;

enum class Encoding { Ascii, LittleEndian, BigEndian };

struct PlyType {
    const char* names[2];
    int bytes;
};
// PLY's numeric types under both of their names (the 1.0 names and the sized ones).
constexpr PlyType kTypes[] = {{{"char", "int8"}, 1},     {{"uchar", "uint8"}, 1},
                              {{"short", "int16"}, 2},   {{"ushort", "uint16"}, 2},
                              {{"int", "int32"}, 4},     {{"uint", "uint32"}, 4},
                              {{"float", "float32"}, 4}, {{"double", "float64"}, 8}};

struct Property {
    std::string name;
    int type = -1;  // index into kTypes
    size_t offset = 0;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> properties;
    bool hasList = false;
    size_t stride = 0;
};

// A comment that carries the map's background colour (GaussianCloud::background): viewers
// skip comments, so the file stays the standard layout.
constexpr std::string_view kBackgroundComment = "livgm_background";

struct Header {
    Encoding encoding = Encoding::LittleEndian;
    std::vector<Element> elements;
    size_t bodyOffset = 0;
    std::optional<std::array<float, 3>> background;
};

// Three finite numbers in [0, 1], or nothing.
std::optional<std::array<float, 3>> parseColour(const std::vector<std::string_view>& w, size_t first) {
    if (w.size() != first + 3) return std::nullopt;
    std::array<float, 3> colour{};
    for (size_t c = 0; c < 3; ++c) {
        const auto word = w[first + c];
        const auto r = std::from_chars(word.data(), word.data() + word.size(), colour[c]);
        if (r.ec != std::errc() || r.ptr != word.data() + word.size() || !(colour[c] >= 0 && colour[c] <= 1))
            return std::nullopt;
    }
    return colour;
}

Status invalid(const std::string& name, const std::string& what) {
    return Status(StatusCode::InvalidInput, name + ": " + what);
}

std::optional<int> typeIndex(std::string_view word) {
    for (int t = 0; t < int(std::size(kTypes)); ++t) {
        if (word == kTypes[t].names[0] || word == kTypes[t].names[1]) return t;
    }
    return std::nullopt;
}

std::vector<std::string_view> words(std::string_view line) {
    std::vector<std::string_view> out;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        const size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
    }
    return out;
}

Result<Header> parseHeader(std::string_view bytes, const std::string& name) {
    constexpr size_t kMaxHeader = 1 << 20;
    if (bytes.substr(0, 4) != "ply\n" && bytes.substr(0, 5) != "ply\r\n") {
        return invalid(name, "not a PLY file (it does not start with the line 'ply')");
    }
    Header header;
    bool sawFormat = false;
    size_t at = bytes.find('\n') + 1;
    for (int lineNo = 2;; ++lineNo) {
        const size_t end = bytes.find('\n', at);
        if (end == std::string_view::npos || end > kMaxHeader) {
            return invalid(name, "the header has no 'end_header' line");
        }
        const auto w = words(bytes.substr(at, end - at));
        at = end + 1;
        const std::string where = "header line " + std::to_string(lineNo) + ": ";
        if (w.size() >= 2 && w[0] == "comment" && w[1] == kBackgroundComment) {
            header.background = parseColour(w, 2);
            if (!header.background)
                return invalid(name, where + "expected 'comment " + std::string(kBackgroundComment) +
                                         " <r> <g> <b>' with each in [0, 1]");
            continue;
        }
        if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
        if (w[0] == "end_header") break;
        if (w[0] == "format") {
            if (w.size() != 3 || w[2] != "1.0")
                return invalid(name, where + "expected 'format <encoding> 1.0'");
            if (w[1] == "ascii")
                header.encoding = Encoding::Ascii;
            else if (w[1] == "binary_little_endian")
                header.encoding = Encoding::LittleEndian;
            else if (w[1] == "binary_big_endian")
                header.encoding = Encoding::BigEndian;
            else
                return invalid(name, where + "unknown format '" + std::string(w[1]) +
                                         "' (ascii, binary_little_endian or binary_big_endian)");
            sawFormat = true;
        } else if (w[0] == "element") {
            uint64_t count = 0;
            const auto parsedCount =
                w.size() == 3 ? std::from_chars(w[2].data(), w[2].data() + w[2].size(), count)
                              : std::from_chars_result{nullptr, std::errc::invalid_argument};
            if (parsedCount.ec != std::errc() || parsedCount.ptr != w[2].data() + w[2].size()) {
                return invalid(name, where + "expected 'element <name> <count>'");
            }
            header.elements.push_back({std::string(w[1]), count, {}, false, 0});
        } else if (w[0] == "property") {
            if (header.elements.empty())
                return invalid(name, where + "a property before any element");
            auto& element = header.elements.back();
            if (w.size() == 5 && w[1] == "list") {
                element.hasList = true;
                element.properties.push_back({std::string(w[4]), -1, 0});
                continue;
            }
            const auto type = w.size() == 3 ? typeIndex(w[1]) : std::nullopt;
            if (!type)
                return invalid(name,
                               where + "expected 'property <type> <name>' with a PLY numeric type");
            element.properties.push_back({std::string(w[2]), *type, element.stride});
            element.stride += size_t(kTypes[*type].bytes);
        } else {
            return invalid(name, where + "unknown keyword '" + std::string(w[0]) + "'");
        }
    }
    if (!sawFormat) return invalid(name, "the header has no 'format' line");
    header.bodyOffset = at;
    return header;
}

// One vertex property as the cloud needs it: where it goes, filled from which column.
struct Column {
    const Property* property = nullptr;
    std::vector<float>* target = nullptr;
    size_t shSlot = 0;  // for SH values: the index within a Gaussian's 3·K coefficients
    bool isSh = false;
};

double decodeBinary(const char* at, int type, bool swap) {
    unsigned char raw[8];
    const int n = kTypes[type].bytes;
    std::memcpy(raw, at, size_t(n));
    if (swap) std::reverse(raw, raw + n);
    auto as = [&](auto v) {
        std::memcpy(&v, raw, sizeof(v));
        return double(v);
    };
    switch (type) {
        case 0:
            return as(int8_t{});
        case 1:
            return as(uint8_t{});
        case 2:
            return as(int16_t{});
        case 3:
            return as(uint16_t{});
        case 4:
            return as(int32_t{});
        case 5:
            return as(uint32_t{});
        case 6:
            return as(float{});
        default:
            return as(double{});
    }
}

}  // namespace

Result<GaussianCloud> parseGaussianPly(std::string_view bytes, const std::string& name) {
    auto parsed = parseHeader(bytes, name);
    if (!parsed.isOk()) return parsed.status();
    const Header& header = parsed.value();
    size_t skipBytes = 0, skipLines = 0;
    const Element* vertex = nullptr;
    for (const auto& e : header.elements) {
        if (e.name == "vertex") {
            vertex = &e;
            break;
        }
        // Elements before the vertices are skipped, which needs their size.
        if (e.hasList && header.encoding != Encoding::Ascii) {
            return invalid(name, "element '" + e.name +
                                     "' before 'vertex' has a list property; "
                                     "put the vertex element first");
        }
        skipBytes += e.count * e.stride;
        skipLines += e.count;
    }
    if (!vertex)
        return invalid(name, "there is no 'vertex' element (a 3DGS PLY keeps its Gaussians there)");
    if (vertex->hasList)
        return invalid(name, "the vertex element has a list property, which a 3DGS PLY never has");

    std::map<std::string, const Property*> byName;
    for (const auto& p : vertex->properties) {
        if (!byName.emplace(p.name, &p).second)
            return invalid(name, "property '" + p.name + "' appears twice");
    }
    // f_rest_ properties must be numbered 0..n−1 without gaps, whatever order they come in.
    size_t rest = 0, largest = 0;
    for (const auto& [propertyName, p] : byName) {
        if (propertyName.rfind("f_rest_", 0) != 0) continue;
        ++rest;
        size_t index = 0;
        const auto suffix = std::string_view(propertyName).substr(7);
        const auto parsedIndex =
            std::from_chars(suffix.data(), suffix.data() + suffix.size(), index);
        if (parsedIndex.ec != std::errc() || parsedIndex.ptr != suffix.data() + suffix.size()) {
            return invalid(name, "property '" + propertyName + "' is not f_rest_<number>");
        }
        largest = std::max(largest, index);
    }
    if (rest > 0 && largest != rest - 1) {
        return invalid(name, "the f_rest_ properties are not numbered 0.." +
                                 std::to_string(rest - 1) + " (f_rest_" + std::to_string(largest) +
                                 " is there; one is missing)");
    }
    int degree = -1;
    for (int d = 0; d <= kMaxShDegree; ++d) {
        if (rest == size_t(3 * (shCoefficients(d) - 1))) degree = d;
    }
    if (degree < 0) {
        return invalid(name, std::to_string(rest) +
                                 " f_rest_ properties: a 3DGS PLY has 0, 9, 24 or 45 "
                                 "(SH degree 0, 1, 2 or 3)");
    }

    GaussianCloud cloud;
    cloud.shDegree = degree;
    if (header.background) cloud.background = *header.background;
    const size_t coefficients = size_t(shCoefficients(degree));
    std::vector<Column> columns;
    auto need = [&](const std::string& property, std::vector<float>* target) -> Status {
        const auto it = byName.find(property);
        if (it == byName.end()) {
            return invalid(
                name,
                "the vertex element has no '" + property +
                    "' property (a 3DGS PLY needs x y z f_dc_0..2 opacity scale_0..2 rot_0..3)");
        }
        columns.push_back({it->second, target, 0, false});
        return Status::ok();
    };
    const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
        if (auto s = need(axes[k], &cloud.mean[k]); !s.isOk()) return s;
    }
    for (int k = 0; k < 3; ++k) {
        if (auto s = need("scale_" + std::to_string(k), &cloud.logScale[k]); !s.isOk()) return s;
    }
    for (int k = 0; k < 4; ++k) {
        if (auto s = need("rot_" + std::to_string(k), &cloud.rotation[k]); !s.isOk()) return s;
    }
    if (auto s = need("opacity", &cloud.opacityLogit); !s.isOk()) return s;
    for (int ch = 0; ch < 3; ++ch) {
        if (auto s = need("f_dc_" + std::to_string(ch), nullptr); !s.isOk()) return s;
        columns.back().isSh = true;
        columns.back().shSlot = size_t(ch);
    }
    for (size_t r = 0; r < rest; ++r) {
        // Channel-major in the file, coefficient-major in memory.
        const size_t ch = r / (coefficients - 1), j = r % (coefficients - 1) + 1;
        // The count and the largest index agree, yet one can be missing: a spelling like
        // f_rest_04 (the same number) takes its place.
        const auto it = byName.find("f_rest_" + std::to_string(r));
        if (it == byName.end()) {
            return invalid(name, "the vertex element has no 'f_rest_" + std::to_string(r) +
                                     "' property (an f_rest_ property is misnumbered)");
        }
        columns.push_back({it->second, nullptr, 3 * j + ch, true});
    }

    const uint64_t count = vertex->count;
    std::string_view body = bytes.substr(header.bodyOffset);
    auto badValue = [&](uint64_t i, const Column& c, double value) {
        return invalid(name, "vertex " + std::to_string(i) + " has " +
                                 (std::isnan(value) ? "NaN" : "an infinite value") + " in '" +
                                 c.property->name + "'; the map is damaged (re-export it)");
    };
    auto store = [&](uint64_t i, const Column& c, double value) {
        if (c.isSh)
            cloud.sh[i * 3 * coefficients + c.shSlot] = float(value);
        else
            (*c.target)[i] = float(value);
    };
    if (header.encoding == Encoding::Ascii) {
        std::vector<double> row(vertex->properties.size());
        size_t at = 0;
        auto nextLine = [&]() -> std::optional<std::string_view> {
            if (at >= body.size()) return std::nullopt;
            size_t end = body.find('\n', at);
            if (end == std::string_view::npos) end = body.size();
            const auto line = body.substr(at, end - at);
            at = end + 1;
            return line;
        };
        for (size_t s = 0; s < skipLines; ++s) {
            if (!nextLine())
                return Status(StatusCode::Truncated,
                              name + ": the file ends inside the elements before 'vertex'");
        }
        for (uint64_t i = 0; i < count; ++i) {
            const auto line = nextLine();
            if (!line) {
                return Status(StatusCode::Truncated,
                              name + ": the header says " + std::to_string(count) +
                                  " vertices but the file ends after " + std::to_string(i));
            }
            const auto w = words(*line);
            if (w.size() != row.size()) {
                return invalid(name, "vertex " + std::to_string(i) + " has " +
                                         std::to_string(w.size()) +
                                         " values, the header declares " +
                                         std::to_string(row.size()) + " properties");
            }
            for (size_t k = 0; k < w.size(); ++k) {
                const std::string text(w[k]);
                char* end = nullptr;
                row[k] = std::strtod(text.c_str(), &end);
                if (end != text.c_str() + text.size()) {
                    return invalid(
                        name, "vertex " + std::to_string(i) + ": '" + text + "' is not a number");
                }
            }
            if (i == 0) cloud.resize(size_t(count));
            for (const auto& c : columns) {
                const double value = row[size_t(c.property - vertex->properties.data())];
                if (!std::isfinite(value)) return badValue(i, c, value);
                store(i, c, value);
            }
        }
    } else {
        const bool swap =
            (header.encoding == Encoding::BigEndian) != (std::endian::native == std::endian::big);
        if (skipBytes > body.size())
            return Status(StatusCode::Truncated,
                          name + ": the file ends inside the elements before 'vertex'");
        body = body.substr(skipBytes);
        const size_t stride = vertex->stride;
        if (stride == 0 || count > body.size() / stride) {
            return Status(StatusCode::Truncated,
                          name + ": the header says " + std::to_string(count) + " vertices of " +
                              std::to_string(stride) + " bytes, but only " +
                              std::to_string(body.size()) +
                              " bytes follow it (the file is truncated or the count is wrong)");
        }
        cloud.resize(size_t(count));
        for (uint64_t i = 0; i < count; ++i) {
            const char* row = body.data() + i * stride;
            for (const auto& c : columns) {
                const double value = decodeBinary(row + c.property->offset, c.property->type, swap);
                if (!std::isfinite(value)) return badValue(i, c, value);
                store(i, c, value);
            }
        }
    }
    return cloud;
}

Result<GaussianCloud> readGaussianPly(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return Status(StatusCode::NotFound, "cannot open " + path + " (does it exist?)");
    std::ostringstream content;
    content << in.rdbuf();
    if (in.bad()) return Status(StatusCode::IoError, "cannot read " + path);
    return parseGaussianPly(content.str(), path);
}

Status writeGaussianPly(const std::string& path, const GaussianCloud& cloud) {
    const int k = cloud.coefficients();
    const int rest = 3 * (k - 1);
    std::string header =
        "ply\nformat binary_little_endian 1.0\ncomment livgm Gaussian map (3DGS layout)\n";
    char background[96];
    std::snprintf(background, sizeof background, "comment %s %.9g %.9g %.9g\n", kBackgroundComment.data(),
                  double(cloud.background[0]), double(cloud.background[1]), double(cloud.background[2]));
    header += background;
    header += "element vertex " + std::to_string(cloud.size()) + "\n";
    auto property = [&](const std::string& name) { header += "property float " + name + "\n"; };
    for (const char* n : {"x", "y", "z", "nx", "ny", "nz", "f_dc_0", "f_dc_1", "f_dc_2"})
        property(n);
    for (int r = 0; r < rest; ++r) property("f_rest_" + std::to_string(r));
    property("opacity");
    for (const char* n : {"scale_0", "scale_1", "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"})
        property(n);
    header += "end_header\n";

    std::FILE* out = std::fopen(path.c_str(), "wb");
    if (!out)
        return Status(StatusCode::IoError, "cannot create " + path + ": " + std::strerror(errno));
    std::fwrite(header.data(), 1, header.size(), out);
    std::vector<float> row(size_t(9 + rest + 8));
    for (size_t i = 0; i < cloud.size(); ++i) {
        size_t n = 0;
        for (int a = 0; a < 3; ++a) row[n++] = cloud.mean[a][i];
        for (int a = 0; a < 3; ++a)
            row[n++] = 0.0f;  // normals: unused by 3DGS, kept for the layout
        const float* sh = cloud.shOf(i);
        for (int ch = 0; ch < 3; ++ch) row[n++] = sh[ch];
        for (int ch = 0; ch < 3; ++ch) {
            for (int j = 1; j < k; ++j) row[n++] = sh[3 * j + ch];
        }
        row[n++] = cloud.opacityLogit[i];
        for (int a = 0; a < 3; ++a) row[n++] = cloud.logScale[a][i];
        for (int a = 0; a < 4; ++a) row[n++] = cloud.rotation[a][i];
        if constexpr (std::endian::native == std::endian::big) {
            for (auto& v : row)
                v = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<uint32_t>(v)));
        }
        std::fwrite(row.data(), sizeof(float), row.size(), out);
    }
    const bool ok = std::ferror(out) == 0;
    if (std::fclose(out) != 0 || !ok)
        return Status(StatusCode::IoError, "cannot write " + path + " (disk full?)");
    return Status::ok();
}

}  // namespace livgm::mapping::gaussians
