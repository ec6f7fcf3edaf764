include(GoogleTest)

# One test executable per module; each links only the module under test (and core).
function(livgm_unit_tests name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE LIVGM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

livgm_unit_tests(livgm_core_tests
    SOURCES core/bounded_queue_test.cpp core/bus_test.cpp core/unit_text_test.cpp
            core/json_writer_test.cpp core/rig_description_test.cpp core/stamp_test.cpp
    LIBS livgm_core)

livgm_unit_tests(livgm_recorder_tests
    SOURCES recorder/cdr_golden_test.cpp recorder/crc32_test.cpp recorder/log_summary_test.cpp recorder/mcap_damage_test.cpp
            recorder/mcap_round_trip_test.cpp recorder/recorder_test.cpp recorder/test_log.cpp
    LIBS livgm_recorder)
target_include_directories(livgm_recorder_tests PRIVATE recorder)

livgm_unit_tests(livgm_drivers_tests
    SOURCES drivers/avia_pattern_test.cpp drivers/avia_still_registration_test.cpp drivers/livox_command_channel_test.cpp drivers/livox_data_test.cpp
            drivers/livox_protocol_test.cpp drivers/camera_pixel_format_test.cpp drivers/camera_usb_link_test.cpp
            drivers/camera_timestamp_latch_test.cpp
            drivers/sim_devices_test.cpp drivers/sim_world_sensors_test.cpp drivers/can_imu_test.cpp
            drivers/l515_test.cpp
    LIBS livgm_drivers livgm_sync livgm_sim livgm_recorder Eigen3::Eigen PkgConfig::LIBUSB livgm_opencv)
target_include_directories(livgm_drivers_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

livgm_unit_tests(livgm_sync_tests
    SOURCES sync/edge_faults_test.cpp sync/edge_generator_test.cpp sync/gpio_test.cpp sync/min_delay_clock_test.cpp
            sync/ptp_state_test.cpp sync/trigger_matcher_test.cpp
    LIBS livgm_sync util)

livgm_unit_tests(livgm_sim_tests
    SOURCES sim/scene_test.cpp sim/trajectory_test.cpp
    LIBS livgm_sim)

# Drivers against their simulated devices over real loopback sockets. Label "realtime": they
# need the simulated Avia to generate its full 240 000 points/s, which sanitized builds cannot.
livgm_unit_tests(livgm_livox_link_tests
    SOURCES ../integration/livox_link_test.cpp ../integration/sim_avia_commands_test.cpp
    LIBS livgm_drivers livgm_sync livgm_sim Eigen3::Eigen
    LABELS realtime)

livgm_unit_tests(livgm_mapping_tests
    SOURCES mapping/gaussian_colour_init_test.cpp mapping/gaussian_depth_test.cpp mapping/gaussian_fit_test.cpp mapping/gaussian_init_test.cpp mapping/gaussian_train_test.cpp mapping/gaussian_densify_test.cpp mapping/gaussian_ply_test.cpp mapping/gaussian_raster_test.cpp
            mapping/vision_points_test.cpp
            mapping/image_metrics_test.cpp
            mapping/point_cloud_metrics_test.cpp
            mapping/trajectory_error_test.cpp
            mapping/voxel_map_test.cpp
    LIBS livgm_mapping)
target_include_directories(livgm_mapping_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# The camera driver against Aravis's fake GigE Vision camera on 127.0.0.1 (its own process per
# test, on GVCP port 3956: one at a time, and not beside hw/rigs/sim.yaml, whose simulated
# camera serves the same port).
add_executable(livgm_aravis_camera_tests ../integration/aravis_camera_test.cpp)
target_link_libraries(livgm_aravis_camera_tests PRIVATE livgm_drivers livgm_sync PkgConfig::ARAVIS livgm_opencv GTest::gtest_main)
gtest_discover_tests(livgm_aravis_camera_tests DISCOVERY_TIMEOUT 30
    PROPERTIES RESOURCE_LOCK sim_rig_ports LABELS realtime)
add_executable(livgm_sim_gige_camera_tests ../integration/sim_gige_camera_test.cpp)
target_link_libraries(livgm_sim_gige_camera_tests PRIVATE livgm_drivers livgm_sync livgm_sim PkgConfig::ARAVIS Eigen3::Eigen GTest::gtest_main)
gtest_discover_tests(livgm_sim_gige_camera_tests DISCOVERY_TIMEOUT 30
    PROPERTIES RESOURCE_LOCK sim_rig_ports LABELS realtime)
