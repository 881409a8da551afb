# libFuzzer target over the request path (fuzz_request.cc). Configure with clang and
# -DGEODESIC_BUILD_FUZZERS=ON (.ci/fuzz.sh does, with ASan+UBSan) and build only this target:
# it compiles core, the generated protos, and two server files (convert, answer_audit), nothing
# else of the service.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "GEODESIC_BUILD_FUZZERS needs clang (libFuzzer): CXX=clang++-14")
endif()
add_executable(fuzz_request fuzz_request.cc ${PROJECT_SOURCE_DIR}/server/convert.cc
                            ${PROJECT_SOURCE_DIR}/server/answer_audit.cc)
target_include_directories(fuzz_request PRIVATE ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(fuzz_request PRIVATE geodesic_core geodesic_proto gRPC::grpc++ fmt::fmt)
target_link_options(fuzz_request PRIVATE -fsanitize=fuzzer)
