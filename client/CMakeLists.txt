# client/: the `geodesic` command-line client (target geodesic_cli, executable "geodesic").
find_package(CLI11 CONFIG REQUIRED)

# grpc.health.v1 stubs for `geodesic health` (Debian ships the proto in /usr/share/grpc-proto).
find_file(GEODESIC_HEALTH_PROTO grpc/health/v1/health.proto PATHS /usr/share/grpc-proto
          NO_DEFAULT_PATH REQUIRED)
get_filename_component(_health_dir ${GEODESIC_HEALTH_PROTO} DIRECTORY)
get_filename_component(_health_root ${_health_dir}/../../.. ABSOLUTE)
set(_health_out ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(_health_srcs ${_health_out}/grpc/health/v1/health.pb.cc ${_health_out}/grpc/health/v1/health.pb.h
                 ${_health_out}/grpc/health/v1/health.grpc.pb.cc
                 ${_health_out}/grpc/health/v1/health.grpc.pb.h)
get_target_property(_grpc_cpp_plugin gRPC::grpc_cpp_plugin LOCATION)
add_custom_command(
  OUTPUT ${_health_srcs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_health_out}
  COMMAND protobuf::protoc -I ${_health_root} --cpp_out=${_health_out} --grpc_out=${_health_out}
          --plugin=protoc-gen-grpc=${_grpc_cpp_plugin} ${GEODESIC_HEALTH_PROTO}
  DEPENDS ${GEODESIC_HEALTH_PROTO} protobuf::protoc
  COMMENT "protoc grpc/health/v1/health.proto (client)"
  VERBATIM)
add_library(geodesic_cli_health_proto STATIC ${_health_srcs})
target_include_directories(geodesic_cli_health_proto SYSTEM PUBLIC ${_health_out})
target_link_libraries(geodesic_cli_health_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# Output formatting, plotting and parsing without gRPC, so they can be tested on their own.
add_library(geodesic_cli_format STATIC output_format.cc svg_plot.cc svg_time_law.cc svg_animate.cc
                                       vector_parse.cc paper_examples.cc surface_embedding.cc
                                       svg_surface.cc)
target_include_directories(geodesic_cli_format PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(geodesic_cli_format PRIVATE geodesic_warnings)

# The 3-D view (view_page.h): one HTML page with the viewer and three.js inlined, and the
# conversion of streamed samples it draws (proto_output.h). The page's files live in the Python
# package (which writes the same page) and are embedded here as byte arrays.
set(_view_assets ${CMAKE_CURRENT_SOURCE_DIR}/python/geodesic_client/view_assets)
set(GEODESIC_VIEW_ASSETS ${_view_assets}/page.html ${_view_assets}/viewer.js
                         ${_view_assets}/third_party/three/three.module.min.js)
# three.js is pinned: the vendored file must be the npm release's (third_party/three/README.md).
set(GEODESIC_THREE_SHA256 08fd7545d13d2c7fb65ab691530a802dafefd638596501854f267d0fb13c39e7)
file(SHA256 ${_view_assets}/third_party/three/three.module.min.js _three_sha256)
if(NOT _three_sha256 STREQUAL GEODESIC_THREE_SHA256)
  message(FATAL_ERROR "three.module.min.js has sha256 ${_three_sha256}, expected "
                      "${GEODESIC_THREE_SHA256} (three@0.170.0 from npm)")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${_view_assets}/third_party/three/three.module.min.js)
set(_view_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cc)
add_custom_command(
  OUTPUT ${_view_assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_view_assets_cc} "-DINPUTS=${GEODESIC_VIEW_ASSETS}"
          -DHEADER=view_assets.h -DNAMESPACE=geodesic::cli::view_assets
          -P ${PROJECT_SOURCE_DIR}/core/cmake/embed_files.cmake
  DEPENDS ${GEODESIC_VIEW_ASSETS} ${PROJECT_SOURCE_DIR}/core/cmake/embed_files.cmake
  COMMENT "Embedding the 3-D view's page, viewer and three.js"
  VERBATIM)
add_library(geodesic_cli_view STATIC view_page.cc scene_file.cc proto_output.cc ${_view_assets_cc})
target_include_directories(geodesic_cli_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(geodesic_cli_view PUBLIC geodesic_cli_format geodesic_proto
                      PRIVATE geodesic_warnings)

# The client's gRPC helpers that tests use on their own: error printing, the surface figure
# fed by EvaluateMetric.
add_library(geodesic_cli_rpc STATIC rpc_error.cc surface_figure.cc)
target_link_libraries(geodesic_cli_rpc PUBLIC geodesic_cli_format geodesic_proto
                      geodesic_rpc_support gRPC::grpc++ PRIVATE geodesic_warnings)

add_executable(geodesic_cli
  main.cc
  baseline_flags.cc
  channel.cc
  cli_options.cc
  cmd_batch.cc
  cmd_health.cc
  cmd_metric.cc
  cmd_robots.cc
  cmd_shoot.cc
  cmd_solve.cc
  cmd_view.cc
  repeat.cc
  surface_flags.cc
  time_law_flags.cc
  trajectory_output.cc)
set_target_properties(geodesic_cli PROPERTIES OUTPUT_NAME geodesic)
target_link_libraries(geodesic_cli PRIVATE geodesic_cli_rpc geodesic_cli_view geodesic_cli_format geodesic_proto geodesic_rpc_support
                      geodesic_cli_health_proto CLI11::CLI11 gRPC::grpc++ geodesic_warnings)
install(TARGETS geodesic_cli RUNTIME DESTINATION bin)
# GCC 12 reports a false -Wnull-dereference inside CLI11's own CLI::detail::split (inlined into
# main.cc's parse); the warning is in the library header, not in our code.
set_source_files_properties(main.cc PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
