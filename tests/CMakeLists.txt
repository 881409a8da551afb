find_package(GTest REQUIRED)
include(GoogleTest)

# One directory per unit under test. Each is added only when present so that the layers can land
# one at a time.
foreach(dir core server client docker bench fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    if(dir STREQUAL "bench" AND NOT GEODESIC_BUILD_BENCHMARKS)
      continue()
    endif()
    if(dir STREQUAL "fuzz" AND NOT GEODESIC_BUILD_FUZZERS)
      continue()
    endif()
    if(dir MATCHES "^(server|client|docker)$" AND NOT GEODESIC_BUILD_SERVICE)
      continue()
    endif()
    add_subdirectory(${dir})
  endif()
endforeach()
