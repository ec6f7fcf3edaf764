# recorder: MCAP writer and reader, ROS 2 CDR encoding and schemas, the recording service.
# It links core only: it never sees a driver (DESIGN.md §2).
add_library(livgm_recorder STATIC
    src/cdr_reader.cpp
    src/chunk_pipeline.cpp
    src/compression.cpp
    src/crc32.cpp
    src/log_recovery.cpp
    src/log_summary.cpp
    src/sync_health.cpp
    src/log_writer.cpp
    src/mcap_reader.cpp
    src/mcap_writer.cpp
    src/posix_output_file.cpp
    src/recorder.cpp
    src/ros2_encoding.cpp
    src/ros2_schemas.cpp
    src/service_notifier.cpp
    src/session.cpp
    src/stream_anomalies.cpp
)
# Our own message definitions (msg/*.msg) become string constants, so the schema text stored in
# every log is exactly the file the interop checks read.
file(READ msg/LidarStatus.msg LIVGM_LIDAR_STATUS_MSG)
file(READ msg/ScanInfo.msg LIVGM_SCAN_INFO_MSG)
file(READ msg/CameraStatus.msg LIVGM_CAMERA_STATUS_MSG)
file(READ msg/FrameInfo.msg LIVGM_FRAME_INFO_MSG)
file(READ msg/TriggerEvent.msg LIVGM_TRIGGER_EVENT_MSG)
file(READ msg/ClockState.msg LIVGM_CLOCK_STATE_MSG)
file(READ msg/SyncStatus.msg LIVGM_SYNC_STATUS_MSG)
file(READ msg/ImuStatus.msg LIVGM_IMU_STATUS_MSG)
configure_file(src/livgm_msgs.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/livgm_msgs.cpp @ONLY)
target_sources(livgm_recorder PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/livgm_msgs.cpp)
target_include_directories(livgm_recorder PUBLIC include PRIVATE src)
target_link_libraries(livgm_recorder
    PUBLIC livgm_core
    PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 PkgConfig::SYSTEMD ZLIB::ZLIB spdlog::spdlog)
