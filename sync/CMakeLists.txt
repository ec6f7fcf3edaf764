# sync: time as a service. GPIO trigger and PPS generation and edge capture (libgpiod 1.6, with a
# fake chip for machines without GPIO), the GPRMC serial line, device clock models, frame to
# trigger matching, PTP supervision through linuxptp's pmc. Uses core only (DESIGN.md §2).
add_library(livgm_sync STATIC
    src/clock_board.cpp
    src/edge_capture.cpp
    src/edge_faults.cpp
    src/edge_generator.cpp
    src/fake_gpio_chip.cpp
    src/gpio_chip.cpp
    src/min_delay_clock.cpp
    src/nmea.cpp
    src/ptp_monitor.cpp
    src/pulse_train.cpp
    src/serial_port.cpp
    src/sync_service.cpp
    src/trigger_matcher.cpp
)
target_include_directories(livgm_sync PUBLIC include)
target_link_libraries(livgm_sync PUBLIC livgm_core PRIVATE PkgConfig::GPIOD spdlog::spdlog)
