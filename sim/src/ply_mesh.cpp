// SPDX-License-Identifier: MIT
#include "ply_mesh.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

namespace livgm::sim {
namespace {

struct Property {
    std::string name, type, countType;  // countType set for list properties
};

struct Element {
    std::string name;
    size_t count = 0;
    std::vector<Property> properties;
};

size_t sizeOf(const std::string& type) {
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
        type == "float32")
        return 4;
    if (type == "double" || type == "float64") return 8;
    return 0;
}

double readBinary(std::istream& in, const std::string& type) {
    char b[8] = {};
    in.read(b, static_cast<std::streamsize>(sizeOf(type)));
    if (type == "char" || type == "int8") return static_cast<int8_t>(b[0]);
    if (type == "uchar" || type == "uint8") return static_cast<uint8_t>(b[0]);
    if (type == "short" || type == "int16") {
        int16_t v;
        std::memcpy(&v, b, 2);
        return v;
    }
    if (type == "ushort" || type == "uint16") {
        uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
    }
    if (type == "int" || type == "int32") {
        int32_t v;
        std::memcpy(&v, b, 4);
        return v;
    }
    if (type == "uint" || type == "uint32") {
        uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
    }
    if (type == "float" || type == "float32") {
        float v;
        std::memcpy(&v, b, 4);
        return v;
    }
    double v;
    std::memcpy(&v, b, 8);
    return v;
}

}  // namespace

core::Result<PlyMesh> readPlyMesh(const std::string& path) {
    const auto bad = [&](const std::string& what) {
        return core::Status(core::StatusCode::InvalidInput, path + ": " + what);
    };
    std::ifstream in(path, std::ios::binary);
    if (!in) return bad("cannot open the mesh file");
    std::string line;
    std::getline(in, line);
    if (line.rfind("ply", 0) != 0) return bad("not a PLY file (it must start with 'ply')");
    std::string format;
    std::vector<Element> elements;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string word;
        words >> word;
        if (word == "format")
            words >> format;
        else if (word == "element") {
            Element e;
            words >> e.name >> e.count;
            elements.push_back(e);
        } else if (word == "property") {
            if (elements.empty()) return bad("a property before any element");
            Property p;
            words >> p.type;
            if (p.type == "list") words >> p.countType >> p.type;
            words >> p.name;
            if (sizeOf(p.type) == 0 || (!p.countType.empty() && sizeOf(p.countType) == 0)) {
                return bad("unknown property type in '" + line + "'");
            }
            elements.back().properties.push_back(p);
        } else if (word == "end_header") {
            break;
        }
    }
    const bool ascii = format == "ascii";
    if (!ascii && format != "binary_little_endian")
        return bad("format '" + format + "' is not supported (ascii or binary_little_endian)");
    PlyMesh mesh;
    for (const auto& e : elements) {
        if (e.count > 50'000'000)
            return bad("element " + e.name + " claims " + std::to_string(e.count) + " entries");
        for (size_t i = 0; i < e.count; ++i) {
            std::istringstream row;
            if (ascii) {
                if (!std::getline(in, line)) return bad("ends inside element " + e.name);
                row.str(line);
            }
            std::istream& src = ascii ? static_cast<std::istream&>(row) : in;
            const auto next = [&](const std::string& type) {
                if (!ascii) return readBinary(src, type);
                double v = 0;
                src >> v;
                return v;
            };
            Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
            for (const auto& p : e.properties) {
                if (!p.countType.empty()) {
                    const auto n = static_cast<size_t>(next(p.countType));
                    if (n > 64) return bad("a face with " + std::to_string(n) + " vertices");
                    std::vector<int> idx(n);
                    for (auto& k : idx) k = static_cast<int>(next(p.type));
                    if (e.name == "face" &&
                        (p.name == "vertex_indices" || p.name == "vertex_index")) {
                        for (size_t k = 1; k + 1 < n; ++k)
                            mesh.triangles.emplace_back(idx[0], idx[k], idx[k + 1]);
                    }
                    continue;
                }
                const double v = next(p.type);
                if (e.name == "vertex" && p.name == "x") xyz.x() = v;
                if (e.name == "vertex" && p.name == "y") xyz.y() = v;
                if (e.name == "vertex" && p.name == "z") xyz.z() = v;
            }
            if (!src) return bad("ends or breaks inside element " + e.name);
            if (e.name == "vertex") mesh.vertices.push_back(xyz);
        }
    }
    for (const auto& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) {
            if (t[k] < 0 || static_cast<size_t>(t[k]) >= mesh.vertices.size())
                return bad("a face refers to a missing vertex");
        }
    }
    if (mesh.triangles.empty()) return bad("the mesh has no faces");
    return mesh;
}

}  // namespace livgm::sim
