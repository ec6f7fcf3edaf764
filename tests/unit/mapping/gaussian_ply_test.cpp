// SPDX-License-Identifier: MIT
// The 3DGS PLY: our files read back exactly, other encodings and layouts read the same, and
// every kind of bad file gets an error that says what is wrong.
#include "livgm/mapping/gaussians/gaussian_ply.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "gaussian_scenes.hpp"

namespace livgm::mapping::gaussians {
namespace {

std::string tempPath(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("livgm_ply_" + name)).string();
}

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

GaussianCloud sampleCloud(int degree, size_t count = 20) {
    testing::SceneShape shape;
    shape.count = count;
    shape.shDegree = degree;
    return testing::randomScene<float>({64, 48, 50, 50, 32, 24}, shape, 3);
}

void expectSameCloud(const GaussianCloud& a, const GaussianCloud& b) {
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.shDegree, b.shDegree);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.mean[k], b.mean[k]);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.logScale[k], b.logScale[k]);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(a.rotation[k], b.rotation[k]);
    EXPECT_EQ(a.opacityLogit, b.opacityLogit);
    EXPECT_EQ(a.sh, b.sh);
    EXPECT_EQ(a.background, b.background);
}

TEST(GaussianPly, OurFilesReadBackBitForBitAtEveryShDegree) {
    for (int degree = 0; degree <= 3; ++degree) {
        auto cloud = sampleCloud(degree);
        cloud.background = {0.1f, 0.45f + 0.1f * float(degree), 1.0f / 3};  // the map's own, in a comment
        const auto path = tempPath("round_trip.ply");
        ASSERT_TRUE(writeGaussianPly(path, cloud).isOk());
        const auto back = readGaussianPly(path);
        ASSERT_TRUE(back.isOk()) << back.status().message();
        expectSameCloud(cloud, back.value());
    }
}

TEST(GaussianPly, TheFileHasTheStandardLayout) {
    const auto cloud = sampleCloud(2, 3);
    const auto path = tempPath("layout.ply");
    ASSERT_TRUE(writeGaussianPly(path, cloud).isOk());
    const auto bytes = readAll(path);
    const size_t body = bytes.find("end_header\n") + 11;
    EXPECT_EQ(bytes.find("ply\nformat binary_little_endian 1.0\n"), 0u);
    EXPECT_NE(bytes.find("element vertex 3\nproperty float x\n"), std::string::npos);
    EXPECT_NE(bytes.find("property float f_rest_23\nproperty float opacity\n"), std::string::npos);
    EXPECT_EQ(bytes.find("f_rest_24"), std::string::npos);
    EXPECT_EQ(bytes.size() - body, 3u * 41 * 4);  // 41 floats per Gaussian
    // Vertex 1, f_rest_8: degree 2 has 8 higher coefficients per channel, so f_rest_8 is
    // green's first (channel-major), SH coefficient 1 of channel 1.
    float value;
    std::memcpy(&value, bytes.data() + body + (41 + 9 + 8) * 4, 4);
    EXPECT_EQ(value, cloud.shOf(1)[3 * 1 + 1]);
    std::memcpy(&value, bytes.data() + body + (41 + 33) * 4, 4);
    EXPECT_EQ(value, cloud.opacityLogit[1]);
}

// A hand-written file: `format` and property declarations, then the body writer.
std::string header(const std::string& format, const std::vector<std::string>& properties,
                   size_t count) {
    std::string h = "ply\nformat " + format + " 1.0\ncomment hand-written\nelement vertex " +
                    std::to_string(count) + "\n";
    for (const auto& p : properties) h += "property " + p + "\n";
    return h + "end_header\n";
}

const std::vector<std::string> kDegree0 = {
    "float x",      "float y",       "float z",       "float f_dc_0",  "float f_dc_1",
    "float f_dc_2", "float opacity", "float scale_0", "float scale_1", "float scale_2",
    "float rot_0",  "float rot_1",   "float rot_2",   "float rot_3"};

TEST(GaussianPly, AsciiAndBigEndianDoublesReadAsTheSameCloud) {
    const std::vector<double> row = {1.5, -2, 3.25, 0.1, 0.2, 0.3, 2.0, -1, -2, -3, 1, 0, 0, 0};
    std::string ascii = header("ascii", kDegree0, 2);
    std::vector<std::string> doubles;
    for (auto p : kDegree0) doubles.push_back("double " + p.substr(6));
    std::string big = header("binary_big_endian", doubles, 2);
    for (int v = 0; v < 2; ++v) {
        for (size_t k = 0; k < row.size(); ++k) {
            ascii += std::to_string(row[k] + v) + (k + 1 < row.size() ? " " : "\n");
            auto bits = std::bit_cast<uint64_t>(row[k] + v);
            bits = __builtin_bswap64(bits);
            big.append(reinterpret_cast<const char*>(&bits), 8);
        }
    }
    const auto a = parseGaussianPly(ascii, "ascii.ply");
    const auto b = parseGaussianPly(big, "big.ply");
    ASSERT_TRUE(a.isOk()) << a.status().message();
    ASSERT_TRUE(b.isOk()) << b.status().message();
    expectSameCloud(a.value(), b.value());
    EXPECT_EQ(a->mean[0][1], 2.5f);
    EXPECT_EQ(a->opacityLogit[0], 2.0f);
    EXPECT_EQ(a->sh[3 * 1 + 2], 1.3f);
}

TEST(GaussianPly, PropertiesInAnyOrderWithExtrasAndOtherTypesAreRead) {
    std::vector<std::string> props = {"uchar red", "float rot_3", "float rot_2", "float rot_1",
                                      "float rot_0"};
    for (int k = 13 - 4; k >= 0; --k) props.push_back(kDegree0[size_t(k)]);
    std::string file = header("binary_little_endian", props, 1);
    file.push_back(char(200));
    const float values[] = {0.5f, 0.25f, 0, 1, -3, -2, -1, 4, 0.3f, 0.2f, 0.1f, 9, 8, 7};
    file.append(reinterpret_cast<const char*>(values), sizeof(values));
    const auto cloud = parseGaussianPly(file, "shuffled.ply");
    ASSERT_TRUE(cloud.isOk()) << cloud.status().message();
    EXPECT_EQ(cloud->rotation[3][0], 0.5f);
    EXPECT_EQ(cloud->rotation[0][0], 1.0f);
    EXPECT_EQ(cloud->mean[0][0], 7.0f);
    EXPECT_EQ(cloud->opacityLogit[0], 4.0f);
    EXPECT_EQ(cloud->sh[0], 0.1f);
}

std::string messageOf(const std::string& bytes) {
    const auto cloud = parseGaussianPly(bytes, "bad.ply");
    return cloud.isOk() ? "(accepted)" : cloud.status().message();
}

std::string validBody(size_t count) {
    std::string body(count * kDegree0.size() * 4, '\0');
    const float one = 1.0f;
    for (size_t i = 0; i < count * kDegree0.size(); ++i) std::memcpy(&body[4 * i], &one, 4);
    return body;
}

TEST(GaussianPly, BadFilesGetErrorsThatSayWhatIsWrong) {
    auto without = [](const std::string& name) {
        std::vector<std::string> p;
        for (const auto& q : kDegree0)
            if (q != "float " + name) p.push_back(q);
        return p;
    };
    EXPECT_EQ(messageOf(header("binary_little_endian", kDegree0, 2) + validBody(2)), "(accepted)");
    EXPECT_NE(messageOf(header("binary_little_endian", without("opacity"), 2) + validBody(2))
                  .find("no 'opacity' property"),
              std::string::npos);
    EXPECT_NE(messageOf(header("binary_little_endian", without("rot_2"), 2) + validBody(2))
                  .find("'rot_2'"),
              std::string::npos);
    const auto truncated = messageOf(header("binary_little_endian", kDegree0, 3) + validBody(2));
    EXPECT_NE(truncated.find("says 3 vertices"), std::string::npos) << truncated;
    EXPECT_NE(messageOf(header("binary_little_endian", kDegree0, 1) + validBody(1).substr(5))
                  .find("truncated"),
              std::string::npos);
    auto nan = validBody(2);
    const float notANumber = std::nanf("");
    std::memcpy(&nan[(14 + 6) * 4], &notANumber, 4);  // vertex 1, opacity
    EXPECT_NE(messageOf(header("binary_little_endian", kDegree0, 2) + nan)
                  .find("vertex 1 has NaN in 'opacity'"),
              std::string::npos);
    EXPECT_NE(messageOf(header("binary_middle_endian", kDegree0, 1))
                  .find("unknown format 'binary_middle_endian'"),
              std::string::npos);
    EXPECT_NE(messageOf("PLY\nformat ascii 1.0\n").find("not a PLY file"), std::string::npos);
    EXPECT_NE(messageOf("ply\nformat ascii 1.0\nelement vertex 1\n").find("no 'end_header'"),
              std::string::npos);
    EXPECT_NE(messageOf(header("ascii", {"float x"}, 0).replace(0, 4, "ply\n")).find("no 'y'"),
              std::string::npos);
    auto sevenRest = kDegree0;
    for (int r = 0; r < 7; ++r) sevenRest.push_back("float f_rest_" + std::to_string(r));
    EXPECT_NE(messageOf(header("binary_little_endian", sevenRest, 0)).find("7 f_rest_ properties"),
              std::string::npos);
    auto gap = kDegree0;
    for (int r = 0; r < 9; ++r) gap.push_back("float f_rest_" + std::to_string(r == 4 ? 10 : r));
    EXPECT_NE(messageOf(header("binary_little_endian", gap, 0)).find("not numbered 0..8"),
              std::string::npos);
    // Count and largest index agree but f_rest_4 is missing, spelt f_rest_04 (what the fuzzer
    // found: it was a std::out_of_range, a crash); a duplicate is refused as one.
    for (const auto& [stand, error] : {std::pair<std::string, std::string>{"f_rest_04", "no 'f_rest_4'"},
                                       {"f_rest_3", "'f_rest_3' appears twice"}}) {
        auto misnumbered = kDegree0;
        for (int r = 0; r < 9; ++r)
            misnumbered.push_back("float " + (r == 4 ? stand : "f_rest_" + std::to_string(r)));
        EXPECT_NE(messageOf(header("binary_little_endian", misnumbered, 0)).find(error),
                  std::string::npos)
            << stand;
    }
    EXPECT_NE(messageOf(header("ascii", kDegree0, 2) + "1 2 3\n").find("vertex 0 has 3 values"),
              std::string::npos);
    EXPECT_NE(messageOf(header("ascii", kDegree0, 1) + std::string(13 * 2, ' ') + "x\n")
                  .find("vertex 0 has 1 values"),
              std::string::npos);
    EXPECT_NE(
        messageOf(header("ascii", {"list uchar int vertex_indices"}, 1)).find("list property"),
        std::string::npos);
    EXPECT_NE(messageOf(header("binary_little_endian", {"half x"}, 1)).find("header line 5"),
              std::string::npos);
    EXPECT_NE(messageOf("ply\nelement vertex 0\nend_header\n").find("no 'format' line"),
              std::string::npos);
    // Our background comment must hold a colour; other tools' comments are anyone's text.
    auto withComment = [&](const std::string& comment) {
        auto h = header("binary_little_endian", kDegree0, 2);
        return messageOf(h.insert(h.find("element"), "comment " + comment + "\n") + validBody(2));
    };
    EXPECT_EQ(withComment("background is the sky"), "(accepted)");
    EXPECT_EQ(withComment("livgm_background 0.2 0.3 1"), "(accepted)");
    for (const char* bad : {"livgm_background 0.2 0.3", "livgm_background 0.2 0.3 1.5", "livgm_background red 0 0"})
        EXPECT_NE(withComment(bad).find("expected 'comment livgm_background <r> <g> <b>'"), std::string::npos) << bad;
    EXPECT_NE(readGaussianPly("/nonexistent/map.ply")
                  .status()
                  .message()
                  .find("cannot open /nonexistent/map.ply"),
              std::string::npos);
}

TEST(GaussianPly, AHugeVertexCountIsRefusedBeforeAnyAllocation) {
    const auto message =
        messageOf(header("binary_little_endian", kDegree0, 1ull << 60) + validBody(1));
    EXPECT_NE(message.find("only 56 bytes follow"), std::string::npos) << message;
}

}  // namespace
}  // namespace livgm::mapping::gaussians
