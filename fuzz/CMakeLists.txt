# libFuzzer harnesses, one per reader (docs/development.md, "Fuzzing"). Configured by the
# `fuzz` preset (clang++); scripts/fuzz.sh runs them. The libraries the harnesses call are
# built with the same instrumentation, so coverage reaches inside them.

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "AUVPLAN_FUZZ needs clang (libFuzzer): use the `fuzz` preset")
endif()

set(AUVPLAN_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
                       -fno-omit-frame-pointer)
# Coverage-guided: the readers, the load pipeline and the service (its HTTP layer and
# re-planning). The planners the service calls are sanitized but not coverage-instrumented:
# their time-limited searches would make coverage vary from run to run of one input.
foreach(lib auvplan_core auvplan_io auvplan_env auvplan_load auvplan_replan auvplan_service)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${AUVPLAN_FUZZ_FLAGS})
  target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
endforeach()
foreach(lib auvplan_paper auvplan_search auvplan_exact auvplan_merge auvplan_registry)
  target_compile_options(${lib} PRIVATE ${AUVPLAN_FUZZ_FLAGS})
  target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
endforeach()

set(AUVPLAN_FUZZERS mission_json load_mission route_json state_json event_json oplib
                    tsiligirides netcdf service http)
foreach(name IN LISTS AUVPLAN_FUZZERS)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE auvplan_load auvplan_io nlohmann_json::nlohmann_json)
  if(name STREQUAL "service" OR name STREQUAL "http")
    target_link_libraries(${name}_fuzz PRIVATE auvplan_service)
  endif()
  target_compile_definitions(${name}_fuzz PRIVATE
                             AUVPLAN_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
  auvplan_flags(${name}_fuzz)
  target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer ${AUVPLAN_FUZZ_FLAGS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(${name}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  list(APPEND fuzz_targets ${name}_fuzz)
endforeach()

# What the `fuzz` build preset builds: the harnesses and the libraries they link, nothing else.
add_custom_target(auvplan_fuzzers DEPENDS ${fuzz_targets})
