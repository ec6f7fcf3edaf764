# sim: the synthetic world (scenes, materials, trajectories, ground truth) that simulated
# drivers draw from. It depends on core only.
add_library(livgm_sim STATIC
    src/ground_truth.cpp
    src/material.cpp
    src/ply_mesh.cpp
    src/scene.cpp
    src/shapes.cpp
    src/trajectory.cpp
    src/world.cpp
)
target_include_directories(livgm_sim PUBLIC include PRIVATE src)
target_link_libraries(livgm_sim PUBLIC livgm_core Eigen3::Eigen)
# Scenes are data files: found here, or under $LIVGM_SCENES when set.
target_compile_definitions(livgm_sim PRIVATE LIVGM_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
