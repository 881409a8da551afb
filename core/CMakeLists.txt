# core/: the geometry library. Depends on Eigen and Ipopt only; never on gRPC or protobuf.
# src/timing/: time-optimal path parameterization (time_optimal.h).
file(GLOB GEODESIC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/timing/*.cc)
add_library(geodesic_core ${GEODESIC_CORE_SOURCES})
target_include_directories(geodesic_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(geodesic_core PUBLIC Eigen3::Eigen PRIVATE PkgConfig::IPOPT geodesic_warnings)
set_target_properties(geodesic_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
