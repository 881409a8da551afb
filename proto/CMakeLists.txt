# proto/: the service API. Generates C++ messages and gRPC stubs into
# ${CMAKE_CURRENT_BINARY_DIR}/gen, preserving the proto paths, so that code includes
# "geodesic/v1/geodesic.grpc.pb.h" and "google/rpc/error_details.pb.h".
#
# Target geodesic_proto: the generated code, linked PUBLIC to protobuf and grpc++.
# The paths are exported for other generators (Python stubs in tests/server):
#   GEODESIC_PROTO_IMPORT_DIRS, GEODESIC_PROTO_FILES (relative to an import dir).

set(GEODESIC_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(GEODESIC_PROTO_IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/third_party
    CACHE INTERNAL "Import dirs of the service protos")
# name, import dir, with gRPC service?
set(_geodesic_protos
    "geodesic/v1/geodesic.proto|${CMAKE_CURRENT_SOURCE_DIR}|grpc"
    "google/rpc/status.proto|${CMAKE_CURRENT_SOURCE_DIR}/third_party|"
    "google/rpc/error_details.proto|${CMAKE_CURRENT_SOURCE_DIR}/third_party|")

get_target_property(_grpc_cpp_plugin gRPC::grpc_cpp_plugin LOCATION)
set(_sources)
set(_files)
foreach(entry ${_geodesic_protos})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 rel)
  list(GET parts 1 dir)
  list(LENGTH parts nparts)
  set(with_grpc "")
  if(nparts GREATER 2)
    list(GET parts 2 with_grpc)
  endif()
  list(APPEND _files ${rel})
  string(REGEX REPLACE "\\.proto$" "" stem ${rel})
  set(outs ${GEODESIC_PROTO_OUT}/${stem}.pb.cc ${GEODESIC_PROTO_OUT}/${stem}.pb.h)
  set(args --cpp_out=${GEODESIC_PROTO_OUT})
  if(with_grpc)
    list(APPEND outs ${GEODESIC_PROTO_OUT}/${stem}.grpc.pb.cc ${GEODESIC_PROTO_OUT}/${stem}.grpc.pb.h)
    list(APPEND args --grpc_out=${GEODESIC_PROTO_OUT} --plugin=protoc-gen-grpc=${_grpc_cpp_plugin})
  endif()
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GEODESIC_PROTO_OUT}
    COMMAND protobuf::protoc -I ${dir} ${args} ${dir}/${rel}
    DEPENDS ${dir}/${rel} protobuf::protoc
    COMMENT "protoc ${rel}"
    VERBATIM)
  list(APPEND _sources ${outs})
endforeach()
set(GEODESIC_PROTO_FILES ${_files} CACHE INTERNAL "Service protos, relative to an import dir")

add_library(geodesic_proto ${_sources})
target_include_directories(geodesic_proto SYSTEM PUBLIC ${GEODESIC_PROTO_OUT})
target_link_libraries(geodesic_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
set_target_properties(geodesic_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Hand-written support shared by server/ and client/ (code names, ...).
add_library(geodesic_rpc_support support/grpc_code_name.cc)
target_include_directories(geodesic_rpc_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(geodesic_rpc_support PUBLIC gRPC::grpc++ PRIVATE geodesic_warnings)
set_target_properties(geodesic_rpc_support PROPERTIES POSITION_INDEPENDENT_CODE ON)
