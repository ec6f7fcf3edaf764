add_subdirectory(unit)

# Command-line behaviour and the third-party reader checks, on real files and real processes.
add_test(NAME cli_bad_input_and_help
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/cli_test.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/cli)

add_test(NAME module_boundaries
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/module_boundaries.sh ${PROJECT_SOURCE_DIR})

add_test(NAME sim_world_sessions
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/sim_world_test.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/sim_world)

# hw/rigs/sim.yaml binds fixed loopback ports (the Avia's 65000, discovery 55000), so the tests
# that record it take turns.
set_tests_properties(cli_bad_input_and_help PROPERTIES RESOURCE_LOCK sim_rig_ports)

# The LIO: synthetic 60 s sessions made once (a fixture), then the accuracy and robustness tests.
add_test(NAME lio_sessions
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/lio_sessions.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/lio)
set_tests_properties(lio_sessions PROPERTIES FIXTURES_SETUP lio_sessions)
add_executable(lio_robustness_test integration/lio_robustness_test.cpp)
target_link_libraries(lio_robustness_test PRIVATE livgm_mapping GTest::gtest)
add_test(NAME lio_robustness
    COMMAND lio_robustness_test ${CMAKE_CURRENT_BINARY_DIR}/work/lio/room.session)
set_tests_properties(lio_robustness PROPERTIES FIXTURES_REQUIRED lio_sessions)
# The same sessions' walks against published figures of people walking (issue 18, point 3).
add_test(NAME walk_realism
    COMMAND bash -c "cd ${CMAKE_CURRENT_BINARY_DIR}/work/lio && /usr/bin/python3 \
        ${CMAKE_CURRENT_SOURCE_DIR}/integration/walk_stats.py --check \
        $(cat room.session)/gt/trajectory.tum $(cat courtyard.session)/gt/trajectory.tum \
        $(cat corridor.session)/gt/trajectory.tum")
set_tests_properties(walk_realism PROPERTIES FIXTURES_REQUIRED lio_sessions)

# The image-metric goldens re-derived from scikit-image and scipy (Debian's python3-skimage).
add_test(NAME image_metric_goldens_oracle
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/unit/mapping/golden/make_image_metric_goldens.py --check)

find_program(NODE node)
if(NOT NODE)
    message(WARNING "node not found: the interop tests are not registered (run scripts/bootstrap)")
    return()
endif()
foreach(compression zstd lz4 none)
    add_test(NAME interop_mcap_${compression}
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interop/record_and_check.sh $<TARGET_FILE:livgm>
                ${PROJECT_SOURCE_DIR}/hw/rigs/sim.yaml ${compression}
                ${CMAKE_CURRENT_BINARY_DIR}/work/interop_${compression})
endforeach()
set_tests_properties(interop_mcap_zstd interop_mcap_lz4 interop_mcap_none PROPERTIES RESOURCE_LOCK sim_rig_ports)
add_test(NAME sim_rig_chain_and_replay
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/sim_rig_chain.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/sim_rig_chain)
# Alone too: it records the rig in real time and checks its trigger, camera and CAN rates and the
# live LIO, which two busy cores beside it spoil (184 trigger edges in 20 s, 16 CAN frames lost,
# the live LIO 2.2-11.5 cm where it gives 1.4-2.5 alone).
set_tests_properties(sim_rig_chain_and_replay PROPERTIES RESOURCE_LOCK sim_rig_ports RUN_SERIAL TRUE TIMEOUT 300)
add_test(NAME live_map
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/live_map.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/live_map)
# Alone, as the chain test: it records the rig in real time and holds its devices to their rates.
set_tests_properties(live_map PROPERTIES RESOURCE_LOCK sim_rig_ports RUN_SERIAL TRUE TIMEOUT 240)
add_test(NAME sim_rig_sync_faults
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/sim_rig_faults.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/sim_rig_faults)
# Alone: it holds clock estimates to 100 us and 1 ppm, which a disk-heavy test beside it spoils
# (1.9 ppm off in a fresh-clone ctest -j2; 0.09 ppm beside two busy loops).
set_tests_properties(sim_rig_sync_faults PROPERTIES RESOURCE_LOCK sim_rig_ports RUN_SERIAL TRUE TIMEOUT 200)
add_test(NAME demo_short
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/demo_test.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/demo)
set_tests_properties(demo_short PROPERTIES RESOURCE_LOCK sim_rig_ports TIMEOUT 200)
add_test(NAME train_gaussian_map
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/train_test.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/train)
add_test(NAME session_report
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/report_test.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/report)
add_test(NAME livox_faults_end_to_end
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/livox_faults.sh $<TARGET_FILE:livgm>
            ${CMAKE_CURRENT_BINARY_DIR}/work/livox_faults)
add_test(NAME log_recover_cut_files
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/log_recover_test.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/log_recover)
add_test(NAME lio_accuracy
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/lio_accuracy.sh $<TARGET_FILE:livgm>
            ${CMAKE_CURRENT_BINARY_DIR}/work/lio)
set_tests_properties(lio_accuracy PROPERTIES FIXTURES_REQUIRED lio_sessions)
# The LIO on an IMU with offsets at power-on, as real ones have: it maps as well and reports them.
add_test(NAME lio_imu_bias
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/lio_imu_bias.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/lio_imu_bias)
# Issue 11, point 2: the LIO joins each 60 s walk at 10 moments of a seeded draw, never still.
add_test(NAME lio_moving_start
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/lio_moving_start.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/work/lio 2)
set_tests_properties(lio_moving_start PROPERTIES FIXTURES_REQUIRED lio_sessions)
# The camera driver over GigE Vision to Aravis's fake camera during a recording, the fake killed
# and restarted in the middle (issue 13, points 4 and 7).
add_test(NAME record_gige_camera
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/record_gige_camera.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/record_gige_camera)
set_tests_properties(record_gige_camera PROPERTIES RESOURCE_LOCK sim_rig_ports TIMEOUT 120)
# The L515 streams of hw/rigs/sim_l515.yaml through the fake V4L2 nodes and the l515 driver
# during a recording (issue 15).
add_test(NAME record_l515
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/record_l515.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/record_l515)
set_tests_properties(record_l515 PROPERTIES RESOURCE_LOCK sim_rig_ports TIMEOUT 120)
add_test(NAME sim_camera_with_aravis_client
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/sim_camera_cli.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/sim_camera_cli)
set_tests_properties(sim_camera_with_aravis_client PROPERTIES RESOURCE_LOCK sim_rig_ports TIMEOUT 60)
add_test(NAME record_faults
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/record_faults.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/record_faults)
# Exit 77: no tmpfs could be mounted (not root); the injected-ENOSPC unit tests still ran.
set_tests_properties(record_faults PROPERTIES RESOURCE_LOCK sim_rig_ports SKIP_RETURN_CODE 77 TIMEOUT 300)
add_executable(gaussian_ply_tool interop/gaussian_ply_tool.cpp)
target_link_libraries(gaussian_ply_tool PRIVATE livgm_mapping)
target_include_directories(gaussian_ply_tool PRIVATE support)
add_test(NAME render_and_eval_images
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/render_test.sh $<TARGET_FILE:livgm>
            $<TARGET_FILE:gaussian_ply_tool> ${CMAKE_CURRENT_BINARY_DIR}/work/render)
add_test(NAME interop_gaussian_ply
    COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/interop/check_gaussian_ply.mjs $<TARGET_FILE:gaussian_ply_tool>
            ${CMAKE_CURRENT_BINARY_DIR}/work/gaussian_ply)
add_test(NAME interop_cdr_golden_oracle
    COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/interop/make_cdr_golden.mjs --check
            ${CMAKE_CURRENT_SOURCE_DIR}/unit/recorder/golden)

# The libFuzzer targets need Debian's clang; scripts/bootstrap installs it.
find_program(CLANGXX clang++)
if(CLANGXX)
    # Seven targets at 20 s each, after building them (about 1.5 min the first time).
    add_test(NAME fuzz_parsers COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz 20 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    # Alone: it keeps a core busy, and the loopback tests measure real-time streams.
    set_tests_properties(fuzz_parsers PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
else()
    message(WARNING "clang++ not found: the fuzz test is not registered (run scripts/bootstrap)")
endif()
add_test(NAME syncd_fake_gpio_gprmc_ptp
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/syncd_test.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/syncd)
set_tests_properties(syncd_fake_gpio_gprmc_ptp PROPERTIES RESOURCE_LOCK sim_rig_ports TIMEOUT 150)
add_test(NAME deploy_units_network_ptp
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/deploy_config_test.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/deploy)
add_test(NAME debian_package
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/package_test.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/package)
add_test(NAME doctor_checks_a_rig
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/doctor_test.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/doctor)
# Aravis's fake camera on GVCP port 3956, as the simulated rig's camera.
set_tests_properties(doctor_checks_a_rig PROPERTIES RESOURCE_LOCK sim_rig_ports TIMEOUT 120)
