# mapping: the LIO, its voxel map and the evaluation. It uses core; mapping/log is the one part
# that reads logs through the recorder (DESIGN.md §2, checked by tests/integration/module_boundaries.sh).
add_library(livgm_mapping STATIC
    eval/image_metrics.cpp
    eval/point_cloud_metrics.cpp
    eval/structure_points.cpp
    eval/trajectory_error.cpp
    eval/tum_trajectory.cpp
    gaussians/gaussian_ply.cpp
    gaussians/initialisation.cpp
    gaussians/keyframes.cpp
    gaussians/colour_init.cpp
    gaussians/lidar_depth.cpp
    gaussians/trainer.cpp
    gaussians/densifier.cpp
    gaussians/train_checkpoint.cpp
    gaussians/vision_points.cpp
    gaussians/rasterizer.cpp
    log/session_reader.cpp
    lio/ieskf.cpp
    lio/lidar_inertial_odometry.cpp
    lio/second_start.cpp
    lio/motion_bootstrap.cpp
    voxelmap/plane_ply.cpp
    voxelmap/voxel_map.cpp
)
target_include_directories(livgm_mapping PUBLIC include)
target_link_libraries(livgm_mapping PUBLIC livgm_core Eigen3::Eigen PRIVATE livgm_recorder livgm_opencv)
# The rasterizer's tile loops are written for the vectoriser: -O3 runs it fully, -fopenmp-simd
# honours their `omp simd` (no OpenMP runtime), and without trapping math it may compute both
# sides of a select.
set_source_files_properties(gaussians/rasterizer.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fopenmp-simd;-fno-trapping-math")
