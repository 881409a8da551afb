# One Google Benchmark executable per tests/bench/bench_*.cc. Not registered with CTest: run them
# by hand (see BENCHMARKS.md). A bench_*.cc that needs the service names it in its file name
# (bench_service*.cc) and is built only with GEODESIC_BUILD_SERVICE.
find_package(benchmark REQUIRED)
# bench_spatial times KDL's ChainDynParam as the anchor (see tests/core/CMakeLists.txt for why
# kdl_parser is found by hand).
pkg_check_modules(OROCOS_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
find_library(GEODESIC_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_path(GEODESIC_KDL_PARSER_INCLUDE kdl_parser/kdl_parser.hpp REQUIRED)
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
  if(name STREQUAL "bench_collision")
    # Reads the example scene with the tests' JSON reader (tests/core/scene_json.h).
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
    target_compile_definitions(${name} PRIVATE GEODESIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  if(name STREQUAL "bench_spatial")
    target_include_directories(${name} SYSTEM PRIVATE ${GEODESIC_KDL_PARSER_INCLUDE})
    target_link_libraries(${name} PRIVATE PkgConfig::OROCOS_KDL ${GEODESIC_KDL_PARSER_LIBRARY})
  endif()
endforeach()
