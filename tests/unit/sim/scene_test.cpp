// Scenes: every shipped scene loads and has what its description promises; bad scene files
// are refused with the file, line and key.
#include "livgm/sim/scene.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "livgm/sim/world.hpp"

namespace livgm::sim {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << text;
    return path;
}

std::shared_ptr<const Scene> scene(const std::string& name) {
    auto s = loadNamedScene(name);
    EXPECT_TRUE(s.isOk()) << s.status().message();
    return s.value();
}

}  // namespace

TEST(Scenes, TheShippedScenesLoad) {
    const auto names = sceneNames();
    for (const char* expected : {"box_room", "room", "corridor", "courtyard", "street"}) {
        EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
        EXPECT_GE(scene(expected)->shapes.size(), 6u) << expected;
    }
}

TEST(Scenes, RoomIsAboutSixByEightWithGlassAndAMesh) {
    const auto room = scene("room");
    const auto box = room->bounds();
    EXPECT_NEAR(box.sizes().x(), 6, 0.01);
    EXPECT_NEAR(box.sizes().y(), 8, 0.01);
    bool glass = false, glossy = false;
    for (const auto& m : room->materials)
        glass |= m.kind == MaterialKind::Glass, glossy |= m.kind == MaterialKind::Glossy;
    EXPECT_TRUE(glass && glossy);
    // Looking along +y from the desk area at table height, the glass partition is in front.
    const auto hit = room->intersect({1.0, 3.5, 1.2}, {0, 1, 0}, 100);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->range, 6.6 - 3.5, 1e-6);
    EXPECT_EQ(hit->material->kind, MaterialKind::Glass);
}

TEST(Scenes, CorridorIsLongAndNarrow) {
    const auto box = scene("corridor")->bounds();
    EXPECT_GE(box.sizes().x(), 30);
    EXPECT_LE(box.sizes().y(), 3);
}

TEST(Scenes, CourtyardIsOpenToTheSky) {
    const auto courtyard = scene("courtyard");
    EXPECT_GE(courtyard->bounds().sizes().x(), 20);
    EXPECT_FALSE(courtyard->intersect({12, 10, 1.4}, {0, 0, 1}, 500).has_value());  // no ceiling
    EXPECT_TRUE(courtyard->intersect({12, 10, 1.4}, {0, 0, -1}, 500).has_value());
}

TEST(Scenes, LidarPassesThroughTransparentGlassCamerasSeeIt) {
    auto s = loadNamedScene("courtyard");
    ASSERT_TRUE(s.isOk());
    const World world(s.value(), makeStill({4, 5, 1.95}), core::Stamp(), 1);
    // Towards the window pane at x 3..5, y 0.1, z 1.2..2.7, in front of the facade at y 0.
    const Eigen::Vector3d dir(0, -1, 0);
    const auto seen = world.raycast({4, 5, 1.95}, dir, 100);
    const auto beam = world.lidarReturn({4, 5, 1.95}, dir, 100, 0.9);
    ASSERT_TRUE(seen && beam);
    EXPECT_NEAR(seen->range, 4.9, 1e-6);  // the pane
    EXPECT_NEAR(beam->range, 5.0, 1e-6);  // the wall behind it
}

TEST(Scenes, MistakesNameTheFileLineAndKey) {
    const std::string base =
        "scene: t\nmaterials:\n  - {name: a, colour: [0.5, 0.5, 0.5]}\nshapes:\n"
        "  - {type: sphere, centre: [0, 0, 1], radius: 1, material: a}\nwalk: {waypoints: [0, 0, "
        "1, 1]}\n";
    auto r = loadScene(writeTemp("ok.yaml", base));
    EXPECT_TRUE(r.isOk()) << r.status().message();

    std::string bad = base;
    bad.replace(bad.find("material: a}"), 12, "material: b}");
    r = loadScene(writeTemp("unknown.yaml", bad));
    ASSERT_FALSE(r.isOk());
    EXPECT_NE(
        r.status().message().find("unknown.yaml:5: shapes[0].material: no material named 'b'"),
        std::string::npos)
        << r.status().message();

    bad = base;
    bad.replace(bad.find("radius: 1"), 9, "radios: 1");
    r = loadScene(writeTemp("typo.yaml", bad));
    ASSERT_FALSE(r.isOk());
    EXPECT_NE(r.status().message().find("shapes[0].radius: required value is missing"),
              std::string::npos)
        << r.status().message();

    bad = base + "  - {type: mesh, file: missing.ply, material: a}\n";
    bad = base;
    bad.insert(bad.find("walk:"), "  - {type: mesh, file: missing.ply, material: a}\n");
    r = loadScene(writeTemp("mesh.yaml", bad));
    ASSERT_FALSE(r.isOk());
    EXPECT_NE(r.status().message().find("missing.ply: cannot open the mesh file"),
              std::string::npos)
        << r.status().message();

    const auto unknown = loadNamedScene("atlantis");
    ASSERT_FALSE(unknown.isOk());
    EXPECT_NE(unknown.status().message().find(
                  "the scenes are: box_room, corridor, courtyard, room, street"),
              std::string::npos)
        << unknown.status().message();
}

}  // namespace livgm::sim
