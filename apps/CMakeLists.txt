# apps: thin mains that wire modules together. Only here do drivers and the recorder meet.
configure_file(livgm/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/livgm/version.hpp)
add_executable(livgm
    livgm/main.cpp
    livgm/eval_images_command.cpp
    livgm/eval_traj_command.cpp
    livgm/image_files.cpp
    livgm/live_lio.cpp
    livgm/lio_command.cpp
    livgm/lio_outputs.cpp
    livgm/log_info_command.cpp
    livgm/log_recover_command.cpp
    livgm/record_command.cpp
    livgm/sync_status_text.cpp
    livgm/syncd_command.cpp
    livgm/doctor_command.cpp
    livgm/render_camera.cpp
    livgm/render_command.cpp
    livgm/record_status.cpp
    livgm/walk_start.cpp
    livgm/live_session.cpp
    livgm/log_player.cpp
    livgm/replay_command.cpp
    livgm/report_command.cpp
    livgm/demo_command.cpp
    livgm/train_command.cpp
    livgm/train_cases.cpp
    livgm/train_outputs.cpp
    livgm/live_map.cpp
    livgm/eval_map_command.cpp
    livgm/sim_render_command.cpp
    livgm/scene_of_session.cpp
    livgm/text_output.cpp
    livgm/log_summary_json.cpp
    livgm/rig_metadata.cpp
    livgm/sim_avia_command.cpp
    livgm/sim_camera_command.cpp
    livgm/sim_export_command.cpp
    livgm/sim_world_command.cpp
)
# The report page is built in, so `livgm report` writes one self-contained file anywhere.
file(READ livgm/report/report_page.html LIVGM_REPORT_PAGE)
file(READ livgm/report/map_report_page.html LIVGM_MAP_REPORT_PAGE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS livgm/report/report_page.html
    livgm/report/map_report_page.html)
configure_file(livgm/report/report_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/report_page.cpp @ONLY)
target_sources(livgm PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/report_page.cpp)
target_include_directories(livgm PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated livgm)
target_link_libraries(livgm PRIVATE livgm_drivers livgm_sync livgm_recorder livgm_mapping livgm_sim CLI11::CLI11 spdlog::spdlog Eigen3::Eigen ZLIB::ZLIB
    livgm_opencv)
