#!/usr/bin/env bash
# Prints the Debian packages that own the shared libraries of the given executables (their full
# ldd closure), one per line, sorted. The Dockerfile's runtime stage installs exactly this set, so
# the image carries no compiler, no headers and no library the binaries do not load.
set -euo pipefail
(($#)) || { echo "usage: $0 EXECUTABLE..." >&2; exit 2; }

owner() {
  # dpkg knows a file under the path its package shipped it at; with merged /usr that may be
  # /lib or /usr/lib, and ldd may report either, or a symlink.
  local path=$1 real candidates=()
  real=$(readlink -f "$path")
  candidates=("$path" "$real")
  for p in "$path" "$real"; do
    case $p in
      /usr/lib/*) candidates+=("${p#/usr}") ;;
      /lib/*) candidates+=("/usr$p") ;;
    esac
  done
  for c in "${candidates[@]}"; do
    if pkg=$(dpkg-query -S "$c" 2>/dev/null | head -n1); then
      echo "${pkg%%:*}"
      return 0
    fi
  done
  echo "runtime-packages.sh: no Debian package owns $path" >&2
  return 1
}

for exe in "$@"; do
  [[ -x $exe ]] || { echo "runtime-packages.sh: $exe is not an executable" >&2; exit 1; }
  if ldd "$exe" | grep -q 'not found'; then
    echo "runtime-packages.sh: $exe has unresolved libraries:" >&2
    ldd "$exe" | grep 'not found' >&2
    exit 1
  fi
  ldd "$exe" | awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// {print $1}'
done | sort -u | while read -r lib; do owner "$lib" || exit 1; done | sort -u
