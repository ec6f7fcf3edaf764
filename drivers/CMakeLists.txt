# drivers: the device interface, the factory, and one folder per device. Drivers publish core
# messages to the bus and never see the recorder (DESIGN.md §2).
add_library(livgm_drivers STATIC
    src/device.cpp
    src/device_factory.cpp
    src/periodic_device.cpp
    sim/analytic_world.cpp
    sim/sim_camera.cpp
    sim/sim_imu.cpp
    sim/sim_lidar.cpp
)
target_include_directories(livgm_drivers PUBLIC include)
target_link_libraries(livgm_drivers PUBLIC livgm_core PRIVATE Eigen3::Eigen)
