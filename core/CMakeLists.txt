# core: time, messages, Status/Result, queues, the bus and config loading. Depends on nothing of ours.
add_library(livgm_core STATIC
    src/bus.cpp
    src/command_output.cpp
    src/config_map.cpp
    src/unit_text.cpp
    src/worker_pool.cpp
    src/json_writer.cpp
    src/memory_policy.cpp
    src/messages.cpp
    src/rig_description.cpp
    src/stamp.cpp
    src/status.cpp
    src/sync_description.cpp
)
target_include_directories(livgm_core PUBLIC include)
target_link_libraries(livgm_core PUBLIC yaml-cpp Threads::Threads)
