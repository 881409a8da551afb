#!/usr/bin/env bash
# Fuzzing step (issue 11): builds tests/fuzz/fuzz_request with clang-14 under ASan+UBSan and
# runs it for GEODESIC_FUZZ_SECONDS (default 60) from the seed corpus in tests/fuzz/corpus.
# Fails on any crash, sanitizer report, leak, input slower than GEODESIC_FUZZ_TIMEOUT (10 s),
# or a run that overshoots its budget by more than a minute. New inputs go to a scratch corpus
# (not the repo); a crashing input is kept in build-fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/deps.sh

jobs=${GEODESIC_JOBS:-$(nproc)}
seconds=${GEODESIC_FUZZ_SECONDS:-60}
timeout_s=${GEODESIC_FUZZ_TIMEOUT:-10}

start=$(date +%s)
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DGEODESIC_WERROR=ON \
  -DGEODESIC_SANITIZE=address -DGEODESIC_BUILD_FUZZERS=ON -DGEODESIC_BUILD_BENCHMARKS=OFF \
  >/dev/null
ninja -C build-fuzz -j "$jobs" fuzz_request
echo "fuzz_request built in $(($(date +%s) - start)) s"

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir -p build-fuzz/artifacts
# halt_on_error: the first UBSan report is a failure; detect_leaks: so is a leak.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
timeout --kill-after=10 $((seconds + 60)) \
  build-fuzz/tests/fuzz/fuzz_request -max_total_time="$seconds" -timeout="$timeout_s" \
  -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
  -artifact_prefix=build-fuzz/artifacts/ "$scratch" tests/fuzz/corpus || status=$?
if ((status != 0)); then
  echo "fuzz_request FAILED (exit $status); reproducer(s):" >&2
  ls -l build-fuzz/artifacts/ >&2
  exit "$status"
fi
echo "fuzz_request: clean for ${seconds} s"
