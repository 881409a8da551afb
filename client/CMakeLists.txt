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
  proto_output.cc
  repeat.cc
  surface_flags.cc
  time_law_flags.cc
  trajectory_output.cc)
set_target_properties(geodesic_cli PROPERTIES OUTPUT_NAME geodesic)
target_link_libraries(geodesic_cli PRIVATE geodesic_cli_rpc geodesic_cli_format geodesic_proto geodesic_rpc_support
                      geodesic_cli_health_proto CLI11::CLI11 gRPC::grpc++ geodesic_warnings)
install(TARGETS geodesic_cli RUNTIME DESTINATION bin)
# GCC 12 reports a false -Wnull-dereference inside CLI11's own CLI::detail::split (inlined into
# main.cc's parse); the warning is in the library header, not in our code.
set_source_files_properties(main.cc PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
