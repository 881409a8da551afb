cmake_minimum_required(VERSION 3.22)
project(geodesic_service VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(GEODESIC_CCACHE ccache)
if(GEODESIC_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${GEODESIC_CCACHE})
endif()

# GEODESIC_SANITIZE: "" (off), "address" (ASan + UBSan) or "thread" (TSan).
set(GEODESIC_SANITIZE "" CACHE STRING "Sanitizer build: '', 'address' (ASan+UBSan) or 'thread'")
option(GEODESIC_BUILD_SERVICE "Build proto/, server/ and client/ (needs gRPC)" ON)
option(GEODESIC_BUILD_TESTS "Build tests/" ON)
option(GEODESIC_BUILD_BENCHMARKS "Build Google Benchmark targets under tests/bench" ON)
option(GEODESIC_WERROR "Treat warnings as errors" OFF)
option(GEODESIC_BUILD_FUZZERS "Build the libFuzzer targets (clang; tests/fuzz)" OFF)
if(GEODESIC_BUILD_FUZZERS)
  # Coverage for libFuzzer in every translation unit; the fuzz targets link -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings for our own targets only (generated protobuf code gets none of this).
add_library(geodesic_warnings INTERFACE)
target_compile_options(geodesic_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused
                       -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
                       -Wimplicit-fallthrough)
if(GEODESIC_WERROR)
  target_compile_options(geodesic_warnings INTERFACE -Werror)
endif()

if(NOT GEODESIC_SANITIZE STREQUAL "" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12's sanitizer instrumentation makes -Wmaybe-uninitialized fire inside libstdc++'s
  # std::regex/std::function (false positives; GCC documents that -fsanitize can add warnings).
  # Likewise -Wnull-dereference inside Eigen's inlined visitors under TSan (search.cc's maxCoeff).
  target_compile_options(geodesic_warnings INTERFACE -Wno-maybe-uninitialized
                                                     -Wno-null-dereference)
endif()
if(NOT GEODESIC_SANITIZE STREQUAL "")
  # Sanitizer builds check invariants too: assert(), Eigen's bounds checks and GEODESIC_DCHECK
  # are on (-UNDEBUG after the build type's -DNDEBUG). Line tables are enough for the reports'
  # stack traces (-g1: a third of the compile time of full debug information).
  add_compile_options(-UNDEBUG -g1)
endif()
if(GEODESIC_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(GEODESIC_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT GEODESIC_SANITIZE STREQUAL "")
  message(FATAL_ERROR "GEODESIC_SANITIZE must be '', 'address' or 'thread'")
endif()

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_subdirectory(core)

if(GEODESIC_BUILD_SERVICE)
  find_package(Protobuf REQUIRED)
  find_package(gRPC CONFIG REQUIRED)
  find_package(spdlog CONFIG REQUIRED)
  foreach(dir proto server client)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()

if(GEODESIC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
