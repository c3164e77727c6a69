# Google Benchmark micro-benchmarks (bench/*.cpp, one executable each).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS bench_sources)
  get_filename_component(stem ${src} NAME_WE)
  add_executable(bench_${stem} ${src})
  target_link_libraries(bench_${stem} PRIVATE auvplan_all benchmark::benchmark)
  auvplan_flags(bench_${stem})
  # The exact planner's internal headers (bench_lp_resolve).
  target_include_directories(bench_${stem} PRIVATE ${CMAKE_SOURCE_DIR}/src)
endforeach()
