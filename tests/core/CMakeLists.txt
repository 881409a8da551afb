# One test executable per tests/core/test_*.cc, each linked with core and GoogleTest.
file(GLOB GEODESIC_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)

# KDL (orocos-kdl and kdl_parser): an independent implementation of kinematics and dynamics for
# the spatial-arm tests only. kdl_parser's pkg-config file needs ROS's pluginlib.pc, which Debian
# does not ship, so its library and headers are found directly.
pkg_check_modules(OROCOS_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
find_package(urdfdom CONFIG REQUIRED)
find_library(GEODESIC_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_path(GEODESIC_KDL_PARSER_INCLUDE kdl_parser/kdl_parser.hpp REQUIRED)
set(GEODESIC_KDL_TESTS test_spatial_arm test_urdf test_collision_model)
# FCL (Debian libfcl-dev 0.7, the collision library MoveIt uses): the independent oracle of the
# signed distances and of the dense path check, for those tests only (core does not link it).
find_package(fcl CONFIG REQUIRED)
set(GEODESIC_FCL_TESTS test_signed_distance test_path_clearance)
# Tests that read data from the source tree (examples/scenes, core/robots/collision).
set(GEODESIC_DATA_TESTS test_collision_model test_path_clearance test_scene)

foreach(src ${GEODESIC_CORE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(core_${name} ${src})
  target_include_directories(core_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  if(name IN_LIST GEODESIC_DATA_TESTS)
    target_compile_definitions(core_${name} PRIVATE GEODESIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  target_link_libraries(core_${name} PRIVATE geodesic_core_internal geodesic_warnings GTest::gtest
                        GTest::gmock GTest::gtest_main)
  if(name IN_LIST GEODESIC_KDL_TESTS)
    target_include_directories(core_${name} SYSTEM PRIVATE ${GEODESIC_KDL_PARSER_INCLUDE})
    target_link_libraries(core_${name} PRIVATE PkgConfig::OROCOS_KDL ${GEODESIC_KDL_PARSER_LIBRARY}
                          urdfdom::urdfdom_model)
  endif()
  if(name IN_LIST GEODESIC_FCL_TESTS)
    target_link_libraries(core_${name} PRIVATE fcl)
  endif()
  gtest_discover_tests(core_${name} TEST_PREFIX "core." DISCOVERY_TIMEOUT 60)
endforeach()
