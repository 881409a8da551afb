#!/usr/bin/env bash
# clang-tidy (.clang-tidy) on the C++ sources of core/, server/ and client/ that a change touches.
# Usage: .ci/tidy.sh BUILD_DIR [BASE]   (BASE: a commit, default HEAD~1; "all": every source)
# BUILD_DIR must hold compile_commands.json (CMake exports it) and the generated protobuf
# headers. Exits non-zero when a check fires (.clang-tidy makes every warning an error).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: .ci/tidy.sh BUILD_DIR [BASE]}
base=${2:-HEAD~1}
tidy=$(command -v clang-tidy-14 || command -v clang-tidy) || {
  echo "tidy.sh: clang-tidy not installed (.ci/deps.sh installs it)" >&2
  exit 1
}
[[ -f $build/compile_commands.json ]] || {
  echo "tidy.sh: $build/compile_commands.json missing (configure with CMake first)" >&2
  exit 1
}
pattern='^(core|server|client)/.*\.cc$'
if [[ $base == all ]]; then
  mapfile -t files < <(git ls-files | grep -E "$pattern" || true)
elif git rev-parse -q --verify "$base^{commit}" >/dev/null; then
  mapfile -t files < <(git diff --name-only --diff-filter=d "$base" -- | grep -E "$pattern" || true)
else
  echo "tidy.sh: no commit $base (a shallow clone?): checking every source" >&2
  mapfile -t files < <(git ls-files | grep -E "$pattern" || true)
fi
if ((${#files[@]} == 0)); then
  echo "tidy.sh: no C++ sources changed since $base"
  exit 0
fi
echo "tidy.sh: ${#files[@]} file(s) since $base"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
printf '%s\0' "${files[@]}" |
  xargs -0 -P "${GEODESIC_JOBS:-$(nproc)}" -n 1 "$tidy" -p "$build" --quiet >"$log" 2>&1 ||
  status=$?
grep -v -E '^[0-9]+ warnings? generated\.$|^Suppressed [0-9]+ warnings|^Use -header-filter' \
  "$log" || true
if ((status != 0)); then
  echo "tidy.sh: clang-tidy found problems (above)" >&2
  exit 1
fi
echo "tidy.sh: clean"
