# Helpers that give every auvplan target the same flags.

# Warnings as errors in our own code only (dependency headers are SYSTEM includes).
function(auvplan_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  if(AUVPLAN_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# auvplan_library(NAME DIRS d1 [d2...] LINKS l1 ...): a static library of every .cpp in the
# given folders under src/ (globbed, so adding a file needs no CMake edit).
function(auvplan_library name)
  cmake_parse_arguments(ARG "" "" "DIRS;LINKS" ${ARGN})
  set(sources)
  foreach(dir IN LISTS ARG_DIRS)
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${dir}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  if(NOT sources)
    # A component not written yet: an interface target, so its dependants still link.
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_SOURCE_DIR}/include)
    target_link_libraries(${name} INTERFACE ${ARG_LINKS})
    return()
  endif()
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_LINKS})
  auvplan_flags(${name})
  if(AUVPLAN_SANITIZE)
    target_link_options(${name} INTERFACE -fsanitize=address,undefined)
  endif()
endfunction()

# auvplan_test(NAME DIRS d1 ... LINKS l1 ...): one GoogleTest executable per test folder.
function(auvplan_test name)
  cmake_parse_arguments(ARG "" "" "DIRS;LINKS" ${ARGN})
  set(sources)
  foreach(dir IN LISTS ARG_DIRS)
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${dir}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE ${ARG_LINKS} GTest::gtest GTest::gtest_main
                                        rapidcheck_gtest rapidcheck)
  target_compile_definitions(${name} PRIVATE
      AUVPLAN_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
      AUVPLAN_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data"
      AUVPLAN_CLI="$<TARGET_FILE:auvplan_cli>")
  auvplan_flags(${name})
  add_dependencies(${name} auvplan_cli)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600)
endfunction()
