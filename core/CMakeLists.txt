# core/: the geometry library. Depends on Eigen, Ipopt and urdfdom only; never on gRPC or
# protobuf.
find_package(urdfdom CONFIG REQUIRED)

file(GLOB GEODESIC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/robots/*.cc)

# The built-in arms' URDFs, embedded as byte arrays (no runtime file paths).
set(GEODESIC_BUILTIN_URDFS ${CMAKE_CURRENT_SOURCE_DIR}/robots/ur5e.urdf
    ${CMAKE_CURRENT_SOURCE_DIR}/robots/ur5.urdf ${CMAKE_CURRENT_SOURCE_DIR}/robots/panda.urdf
    ${CMAKE_CURRENT_SOURCE_DIR}/robots/iiwa14.urdf)
set(GEODESIC_EMBEDDED_CC ${CMAKE_CURRENT_BINARY_DIR}/embedded_urdfs.cc)
add_custom_command(
  OUTPUT ${GEODESIC_EMBEDDED_CC}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${GEODESIC_EMBEDDED_CC} "-DINPUTS=${GEODESIC_BUILTIN_URDFS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${GEODESIC_BUILTIN_URDFS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the built-in URDFs"
  VERBATIM)

add_library(geodesic_core ${GEODESIC_CORE_SOURCES} ${GEODESIC_EMBEDDED_CC})
target_include_directories(geodesic_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(geodesic_core PUBLIC Eigen3::Eigen PRIVATE PkgConfig::IPOPT
                      urdfdom::urdfdom_model geodesic_warnings)
set_target_properties(geodesic_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
