# One test executable per tests/core/test_*.cc, each linked with core and GoogleTest.
file(GLOB GEODESIC_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
foreach(src ${GEODESIC_CORE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(core_${name} ${src})
  target_include_directories(core_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(core_${name} PRIVATE geodesic_core_internal geodesic_warnings GTest::gtest
                        GTest::gmock GTest::gtest_main)
  gtest_discover_tests(core_${name} TEST_PREFIX "core." DISCOVERY_TIMEOUT 60)
endforeach()
