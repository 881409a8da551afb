# One Google Benchmark executable per tests/bench/bench_*.cc. Not registered with CTest: run them
# by hand (see BENCHMARKS.md). A bench_*.cc that needs the service names it in its file name
# (bench_service*.cc) and is built only with GEODESIC_BUILD_SERVICE.
find_package(benchmark REQUIRED)
file(GLOB GEODESIC_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
foreach(src ${GEODESIC_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^bench_service" AND NOT TARGET geodesic_server_lib)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE geodesic_core geodesic_warnings benchmark::benchmark)
  if(name MATCHES "^bench_service")
    target_link_libraries(${name} PRIVATE geodesic_server_lib)
  endif()
endforeach()
