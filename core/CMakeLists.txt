# core/: the geometry library. Depends on Eigen and Ipopt only; never on gRPC or protobuf.
#
#   include/geodesic/  the public API
#   src/common/        status, sampling plans, formatting and clock helpers
#   src/geometry/      the Metric machinery (definiteness, Christoffel symbols), verification
#                      manifolds, the joint-interpolation baseline
#   src/integrate/     Dormand–Prince, the geodesic ODE (with its variational equations), shooting
#   src/robots/        robots, joint limits and the metrics they induce
#   src/two_point/     the two-point solver: problem, discrete energy, Newton and Ipopt back ends,
#                      polish, sampling
# Internal headers live beside their sources and are included as "two_point/energy.h"; tests reach
# them through the geodesic_core_internal target, never through relative paths.
file(GLOB_RECURSE GEODESIC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(geodesic_core ${GEODESIC_CORE_SOURCES})
target_include_directories(geodesic_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(geodesic_core PUBLIC Eigen3::Eigen PRIVATE PkgConfig::IPOPT geodesic_warnings)
set_target_properties(geodesic_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# For white-box tests of core's internals (tests/core only).
add_library(geodesic_core_internal INTERFACE)
target_include_directories(geodesic_core_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(geodesic_core_internal INTERFACE geodesic_core)
