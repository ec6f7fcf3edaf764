add_subdirectory(unit)

# Command-line behaviour and the third-party reader checks, on real files and real processes.
add_test(NAME cli_bad_input_and_help
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/cli_test.sh $<TARGET_FILE:livgm>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/cli)

add_test(NAME module_boundaries
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/module_boundaries.sh ${PROJECT_SOURCE_DIR})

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
add_test(NAME interop_cdr_golden_oracle
    COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/interop/make_cdr_golden.mjs --check
            ${CMAKE_CURRENT_SOURCE_DIR}/unit/recorder/golden)
