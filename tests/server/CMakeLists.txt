# Server tests: one gtest executable per test_*.cc (in-process server on a loopback port), and a
# Python client (Debian's python3-grpcio) against a real geodesic_server process.
# Under TSan, ignore interceptor reports from inside Debian's uninstrumented gRPC/Abseil.
set(GEODESIC_SERVER_TEST_ENV "")
if(GEODESIC_SANITIZE STREQUAL "thread")
  set(GEODESIC_SERVER_TEST_ENV "TSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tsan.supp")
endif()
file(GLOB GEODESIC_SERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
foreach(src ${GEODESIC_SERVER_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(server_${name} ${src})
  target_include_directories(server_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(server_${name} PRIVATE geodesic_server_lib geodesic_warnings GTest::gtest
                        GTest::gtest_main)
  # server_process.h runs the real binary.
  target_compile_definitions(server_${name}
                             PRIVATE GEODESIC_SERVER_BINARY="$<TARGET_FILE:geodesic_server>")
  add_dependencies(server_${name} geodesic_server)
  # The soak and latency tests measure the server: nothing else runs beside them.
  set(serial FALSE)
  if(name STREQUAL "test_service_soak")
    set(serial TRUE)
  endif()
  gtest_discover_tests(server_${name} TEST_PREFIX "server." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 120 RUN_SERIAL ${serial}
                                  ENVIRONMENT "${GEODESIC_SERVER_TEST_ENV}")
endforeach()

# Python stubs, generated at build time from the same protos (plus the health and reflection
# protos shipped by Debian's grpc-proto, for the generic-tool checks).
find_program(GEODESIC_PYTHON /usr/bin/python3 NO_DEFAULT_PATH)
find_program(GEODESIC_GRPC_PYTHON_PLUGIN grpc_python_plugin)
set(_grpc_proto_dir /usr/share/grpc-proto)
if(GEODESIC_PYTHON AND GEODESIC_GRPC_PYTHON_PLUGIN AND EXISTS ${_grpc_proto_dir}/grpc/health/v1/health.proto)
  set(_py_out ${CMAKE_CURRENT_BINARY_DIR}/py)
  set(_py_protos
      "${PROJECT_SOURCE_DIR}/proto|geodesic/v1/geodesic.proto|geodesic/v1/geodesic"
      "${PROJECT_SOURCE_DIR}/proto/third_party|google/rpc/status.proto|google/rpc/status"
      "${PROJECT_SOURCE_DIR}/proto/third_party|google/rpc/error_details.proto|google/rpc/error_details"
      # Imported relative to grpc/: a top-level "grpc" package would shadow python3-grpcio.
      "${_grpc_proto_dir}/grpc|health/v1/health.proto|health/v1/health"
      "${_grpc_proto_dir}/grpc|reflection/v1alpha/reflection.proto|reflection/v1alpha/reflection")
  set(_py_outputs)
  foreach(entry ${_py_protos})
    string(REPLACE "|" ";" parts "${entry}")
    list(GET parts 0 dir)
    list(GET parts 1 rel)
    list(GET parts 2 stem)
    set(outs ${_py_out}/${stem}_pb2.py ${_py_out}/${stem}_pb2_grpc.py)
    add_custom_command(
      OUTPUT ${outs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_py_out}
      COMMAND protobuf::protoc -I ${dir} --python_out=${_py_out} --grpc_python_out=${_py_out}
              --plugin=protoc-gen-grpc_python=${GEODESIC_GRPC_PYTHON_PLUGIN} ${dir}/${rel}
      DEPENDS ${dir}/${rel}
      COMMENT "python stubs for ${rel}"
      VERBATIM)
    list(APPEND _py_outputs ${outs})
  endforeach()
  add_custom_target(geodesic_python_stubs ALL DEPENDS ${_py_outputs})
  add_test(NAME server.python_client
           COMMAND ${GEODESIC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_client.py
                   --server $<TARGET_FILE:geodesic_server> --stubs ${_py_out})
  set_tests_properties(server.python_client PROPERTIES TIMEOUT 120
                       ENVIRONMENT "${GEODESIC_SERVER_TEST_ENV}")
else()
  message(WARNING "python3-grpcio stubs cannot be generated (need /usr/bin/python3, "
                  "grpc_python_plugin, grpc-proto): server.python_client not registered")
endif()
