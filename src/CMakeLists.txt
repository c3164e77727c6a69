# One static library per component; the folder layout is the architecture
# (docs/architecture.md). Each library globs its folder's .cpp files, so adding a file
# needs no edit here.

# Model, evaluation, planner interface: what everything else builds on.
auvplan_library(auvplan_core DIRS model eval planners
                LINKS fmt::fmt Threads::Threads)
# File formats: mission/route JSON, OPLib, Tsiligirides.
auvplan_library(auvplan_io DIRS io
                LINKS auvplan_core nlohmann_json::nlohmann_json)
# Planner families.
auvplan_library(auvplan_paper DIRS planners/paper LINKS auvplan_core)
auvplan_library(auvplan_search DIRS planners/search planners/search/operators LINKS auvplan_core)
auvplan_library(auvplan_exact DIRS planners/exact
                LINKS auvplan_core auvplan_search PkgConfig::CBC PkgConfig::CLP)
# Tour merging: the ILS's elite routes merged by the exact planner ("auto").
auvplan_library(auvplan_merge DIRS planners/merge LINKS auvplan_search auvplan_exact)
auvplan_library(auvplan_registry DIRS planners/registry
                LINKS auvplan_paper auvplan_search auvplan_exact auvplan_merge)
# Scenario generator (paper-style missions, Monte Carlo topologies).
auvplan_library(auvplan_scenario DIRS scenario LINKS auvplan_core auvplan_registry)
# The real ocean: geodesy, currents, no-go zones, bathymetry, energy.
# Takes typed specs only (MissionSpec::environment, read by auvplan_io).
auvplan_library(auvplan_env DIRS env
                LINKS auvplan_core GeographicLib::GeographicLib PkgConfig::NETCDF)
# The one load pipeline (files and text): format detection, reader, environment step,
# validation.
auvplan_library(auvplan_load DIRS load LINKS auvplan_io auvplan_env)
# Exports to vehicle software and SVG plots.
auvplan_library(auvplan_export DIRS export plot LINKS auvplan_env auvplan_io)
# Benchmark runner (auvplan bench): planners over a folder of instances vs references.
auvplan_library(auvplan_analysis DIRS analysis LINKS auvplan_registry auvplan_load)
# Mission state, events and re-planning; closed-loop simulation.
# The state and the events arrive typed (auvplan_io reads them); auvplan_io is linked for
# the re-plan result's route document.
auvplan_library(auvplan_replan DIRS replan LINKS auvplan_registry auvplan_io)
auvplan_library(auvplan_sim DIRS sim LINKS auvplan_replan auvplan_scenario)
# HTTP planning service with its SQLite store.
auvplan_library(auvplan_service DIRS service
                LINKS auvplan_replan auvplan_load PkgConfig::SQLITE3 Threads::Threads
                      cpp-httplib OpenSSL::SSL OpenSSL::Crypto)
if(TARGET auvplan_service AND HTTPLIB_INCLUDE_DIR)
  get_target_property(service_type auvplan_service TYPE)
  if(service_type STREQUAL "STATIC_LIBRARY")
    target_include_directories(auvplan_service SYSTEM PUBLIC ${HTTPLIB_INCLUDE_DIR})
    # Debian's libcpp-httplib is compiled with these; the header must see the same layout.
    target_compile_definitions(auvplan_service PUBLIC CPPHTTPLIB_OPENSSL_SUPPORT
                               CPPHTTPLIB_ZLIB_SUPPORT CPPHTTPLIB_BROTLI_SUPPORT)
  endif()
endif()

# The umbrella target the CLI, tests and benchmarks link.
add_library(auvplan_all INTERFACE)
target_link_libraries(auvplan_all INTERFACE auvplan_core auvplan_io auvplan_load auvplan_registry
                      auvplan_scenario auvplan_env auvplan_export auvplan_analysis auvplan_replan
                      auvplan_sim auvplan_service)

# The CLI: one file per subcommand, each registering itself (src/cli/command.hpp).
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(auvplan_cli ${cli_sources})
set_target_properties(auvplan_cli PROPERTIES OUTPUT_NAME auvplan
                                             RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_include_directories(auvplan_cli PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(auvplan_cli PRIVATE auvplan_all CLI11::CLI11 nlohmann_json::nlohmann_json)
auvplan_flags(auvplan_cli)
