# core/: the geometry library. Depends on Eigen, Ipopt and urdfdom only; never on gRPC or
# protobuf.
#
#   include/geodesic/  the public API
#   src/common/        status, sampling plans, formatting and clock helpers
#   src/geometry/      the Metric machinery (definiteness, Christoffel symbols), verification
#                      manifolds, the joint-interpolation baseline
#   src/integrate/     Dormand–Prince, the geodesic ODE (with its variational equations), shooting
#   src/robots/        robots (planar arms, spatial arms from URDF, the built-in registry), joint
#                      limits and the metrics they induce
#   src/two_point/     the two-point solver: problem, discrete energy, Newton and Ipopt back ends,
#                      polish, sampling
#   src/timing/        time-optimal path parameterization (TOPP-RA) under joint limits
#   src/collision/     scenes, the sphere collision checker, the dense path clearance check
#   robots/            the built-in arms' URDFs with their provenance (SOURCES.md), and their
#                      collision spheres (robots/collision/, SOURCES.md there)
# Internal headers live beside their sources and are included as "two_point/energy.h"; tests reach
# them through the geodesic_core_internal target, never through relative paths.
find_package(urdfdom CONFIG REQUIRED)

file(GLOB_RECURSE GEODESIC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)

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

# The built-in arms' collision spheres (core/robots/collision/SOURCES.md), as C++ tables.
set(GEODESIC_BUILTIN_SPHERES ${CMAKE_CURRENT_SOURCE_DIR}/robots/collision/panda_spheres.json
    ${CMAKE_CURRENT_SOURCE_DIR}/robots/collision/ur5_spheres.json
    ${CMAKE_CURRENT_SOURCE_DIR}/robots/collision/iiwa14_spheres.json)
set(GEODESIC_EMBEDDED_SPHERES_CC ${CMAKE_CURRENT_BINARY_DIR}/embedded_spheres.cc)
add_custom_command(
  OUTPUT ${GEODESIC_EMBEDDED_SPHERES_CC}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${GEODESIC_EMBEDDED_SPHERES_CC}
          "-DINPUTS=${GEODESIC_BUILTIN_SPHERES}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_spheres.cmake
  DEPENDS ${GEODESIC_BUILTIN_SPHERES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_spheres.cmake
  COMMENT "Embedding the built-in arms' collision spheres"
  VERBATIM)

add_library(geodesic_core ${GEODESIC_CORE_SOURCES} ${GEODESIC_EMBEDDED_CC}
                          ${GEODESIC_EMBEDDED_SPHERES_CC})
target_include_directories(geodesic_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(geodesic_core PUBLIC Eigen3::Eigen PRIVATE PkgConfig::IPOPT
                      urdfdom::urdfdom_model geodesic_warnings)
set_target_properties(geodesic_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# For white-box tests of core's internals (tests/core only).
add_library(geodesic_core_internal INTERFACE)
target_include_directories(geodesic_core_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(geodesic_core_internal INTERFACE geodesic_core)
