#!/usr/bin/env bash
# The test command (README: "Run the tests"). Installs what it needs, then builds and runs:
#   1. the full test suite (warnings as errors), including the container image test, and
#      clang-tidy on the sources the last commit changed (.ci/tidy.sh);
#   2. the test suite again under ASan+UBSan (all but the image test);
#   3. the server tests under TSan.
# Set GEODESIC_TEST_QUICK=1 to run step 1 only.
set -euo pipefail
cd "$(dirname "$0")/.."
GEODESIC_WITH_CONTAINER_TOOLS=1 bash .ci/deps.sh

jobs=${GEODESIC_JOBS:-$(nproc)}
step() { printf '\n==== %s (%s)\n' "$1" "$(date -u +%H:%M:%S)"; }

configure_and_build() {  # dir, extra cmake args...
  local dir=$1; shift
  cmake -S . -B "$dir" -G Ninja -DGEODESIC_WERROR=ON "$@" >/dev/null
  ninja -C "$dir" -j "$jobs"
}

# CI's plain build has no debug information (a large share of the compile time of the
# template-heavy units); the sanitizer builds keep line tables only (-g1, CMakeLists.txt).
step "build (-O2, no debug information)"
configure_and_build build -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG"
step "clang-tidy (the sources the last commit changed)"
bash .ci/tidy.sh build
step "tests"
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 900

if [[ "${GEODESIC_TEST_QUICK:-0}" == 1 ]]; then exit 0; fi

step "build (ASan+UBSan)"
configure_and_build build-asan -DGEODESIC_SANITIZE=address -DGEODESIC_BUILD_BENCHMARKS=OFF
step "tests under ASan+UBSan"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs" -LE image --timeout 900

step "build (TSan, server and its tests)"
cmake -S . -B build-tsan -G Ninja -DGEODESIC_WERROR=ON -DGEODESIC_SANITIZE=thread \
  -DGEODESIC_BUILD_BENCHMARKS=OFF >/dev/null
ninja -C build-tsan -j "$jobs" tests/server/all geodesic_server
step "server tests under TSan"
# (tests/server/CMakeLists.txt sets TSAN_OPTIONS with its suppressions for Debian's
# uninstrumented gRPC and Abseil.)
ctest --test-dir build-tsan --output-on-failure -j "$jobs" -R '^server\.' --timeout 900
step "done"
