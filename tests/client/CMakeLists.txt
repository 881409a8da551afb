# The CLI's figure writers on their own (no server).
add_executable(client_test_svg_figures test_svg_figures.cc)
target_link_libraries(client_test_svg_figures PRIVATE geodesic_cli_format geodesic_warnings
                      GTest::gtest GTest::gtest_main)
gtest_discover_tests(client_test_svg_figures TEST_PREFIX "client." DISCOVERY_TIMEOUT 60)
# The 3-D view's page writer and scene files on their own (no server, no browser).
add_executable(client_test_view_page test_view_page.cc)
target_link_libraries(client_test_view_page PRIVATE geodesic_cli_view geodesic_warnings
                      GTest::gtest GTest::gtest_main)
gtest_discover_tests(client_test_view_page TEST_PREFIX "client." DISCOVERY_TIMEOUT 60)

# End-to-end tests of the CLI against real geodesic_server processes on loopback.

# The Python package's checked-in stubs equal what protoc makes of proto/ now.
find_program(GEODESIC_GRPC_PYTHON_PLUGIN grpc_python_plugin)
if(GEODESIC_GRPC_PYTHON_PLUGIN AND TARGET protobuf::protoc)
  add_test(NAME client.python_stubs
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/client/python/tools/generate_stubs.py
                   --check --protoc $<TARGET_FILE:protobuf::protoc>
                   --grpc-python-plugin ${GEODESIC_GRPC_PYTHON_PLUGIN})
  set_tests_properties(client.python_stubs PROPERTIES TIMEOUT 60 LABELS "client;python")
endif()
if(NOT TARGET geodesic_cli OR NOT TARGET geodesic_server)
  return()
endif()
set(_py /usr/bin/python3)
foreach(suite Formats CaseACsv Json Svg RealArms TimeOptimal ExitCodes PaperExamples Progress
              LoadBalancing TlsAndToken Batch PinvBaselines Surface)
  add_test(NAME client.${suite}
           COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/cli_e2e_test.py $<TARGET_FILE:geodesic_cli>
                   $<TARGET_FILE:geodesic_server> ${suite})
  set_tests_properties(client.${suite} PROPERTIES TIMEOUT 300 LABELS client)
endforeach()

# The Python client package (client/python): installed into a fresh venv and run against real
# servers, compared with this CLI's numbers.
add_test(NAME client.python_package
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_package.py
                 $<TARGET_FILE:geodesic_cli> $<TARGET_FILE:geodesic_server>)
set_tests_properties(client.python_package PROPERTIES TIMEOUT 300 LABELS "client;python")

# The figures (trajectory plot, animation) made by the real CLI, checked as SVG and rendered in
# headless Chromium (skipped, with the reason, only when chromium is not installed).
add_test(NAME client.figures_in_chromium
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/figure_pixels_test.py
                 $<TARGET_FILE:geodesic_cli> $<TARGET_FILE:geodesic_server>)
set_tests_properties(client.figures_in_chromium PROPERTIES TIMEOUT 600 LABELS client
                     SKIP_RETURN_CODE 77)
# The 3-D view (--view, geodesic view) made by the real CLI, driven in headless Chromium over the
# DevTools protocol (WebGL on SwiftShader): offline, no console errors, pixels where the page's
# projection says, the JSON equal to the CSV, obstacles, spheres, play, the page's size.
add_test(NAME client.view_in_chromium
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/view_in_chromium_test.py
                 $<TARGET_FILE:geodesic_cli> $<TARGET_FILE:geodesic_server>)
set_tests_properties(client.view_in_chromium PROPERTIES TIMEOUT 600 LABELS client
                     SKIP_RETURN_CODE 77)
# The Riemannian surface (Fig. 5): the embedding on closed-form metrics and fed by an in-process
# server.
add_executable(client_test_surface_embedding test_surface_embedding.cc)
target_include_directories(client_test_surface_embedding PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
target_link_libraries(client_test_surface_embedding PRIVATE geodesic_cli_rpc geodesic_server_lib
                      geodesic_warnings GTest::gtest GTest::gtest_main)
gtest_discover_tests(client_test_surface_embedding TEST_PREFIX "client." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 120 LABELS client)
