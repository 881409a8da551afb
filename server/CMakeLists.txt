# server/: the gRPC layer over core. geodesic_server_lib holds everything but main() so that the
# tests and the benchmark run the real service in-process.
find_package(CLI11 CONFIG REQUIRED)

add_library(geodesic_server_lib answer_audit.cc auth.cc convert.cc logging.cc peer_limits.cc
            server.cc service.cc slot_lender.cc write_guard.cc)
target_include_directories(geodesic_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(geodesic_server_lib
  PUBLIC geodesic_core geodesic_proto geodesic_rpc_support gRPC::grpc++ spdlog::spdlog
  PRIVATE gRPC::grpc++_reflection geodesic_warnings)

add_executable(geodesic_server main.cc)
target_link_libraries(geodesic_server PRIVATE geodesic_server_lib CLI11::CLI11 geodesic_warnings)
# GCC 12 reports a -Wnull-dereference false positive inside CLI11's inlined std::vector<string>
# code (CLI/StringTools.hpp, detail::split); it is not in our code.
set_source_files_properties(main.cc PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
