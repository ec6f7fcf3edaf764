# drivers: the device interface, the factory, and one folder per device. Drivers publish core
# messages to the bus and never see the recorder (DESIGN.md §2).
add_library(livgm_drivers STATIC
    src/camera_info.cpp
    src/device.cpp
    src/device_factory.cpp
    src/device_probe.cpp
    src/periodic_device.cpp
    canimu/axis_mapping.cpp
    canimu/bosch_mm_protocol.cpp
    canimu/can_bus_state.cpp
    canimu/can_imu.cpp
    canimu/can_transport.cpp
    canimu/fake_can_bus.cpp
    canimu/socketcan_transport.cpp
    camera/aravis_camera.cpp
    camera/timestamp_latch.cpp
    camera/genicam_settings.cpp
    camera/jpeg_preview.cpp
    camera/pixel_format.cpp
    camera/usb_link.cpp
    l515/buffer_verdict.cpp
    l515/fake_video_node.cpp
    l515/l515_discovery.cpp
    l515/l515_formats.cpp
    l515/l515_stream.cpp
    l515/linux_video_device.cpp
    livox/command_channel.cpp
    livox/commands.cpp
    livox/control_frame.cpp
    livox/data_packet.cpp
    livox/device_clock.cpp
    livox/discovery_listener.cpp
    livox/livox_crc.cpp
    livox/livox_lidar.cpp
    livox/scan_assembler.cpp
    livox/status_word.cpp
    net/udp_socket.cpp
    sim/avia_firmware.cpp
    sim/avia_scan_model.cpp
    sim/sim_avia.cpp
    sim/sim_can_imu.cpp
    sim/sim_camera.cpp
    sim/ray_tiles.cpp
    sim/sim_camera_genicam.cpp
    sim/sim_gige_camera.cpp
    sim/sim_imu.cpp
    sim/sim_l515.cpp
    sim/sim_lidar.cpp
)
target_include_directories(livgm_drivers PUBLIC include)
target_link_libraries(livgm_drivers PUBLIC livgm_core PRIVATE livgm_sim Eigen3::Eigen ZLIB::ZLIB spdlog::spdlog PkgConfig::ARAVIS PkgConfig::LIBUSB livgm_opencv)
