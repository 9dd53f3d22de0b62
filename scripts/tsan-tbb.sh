#!/usr/bin/env bash
# Builds Debian's own oneTBB (the source package of the installed libtbb-dev,
# same version, Debian's patches applied) with -fsanitize=thread into DIR
# (default build-tsan-tbb), so that ThreadSanitizer sees the synchronisation
# inside TBB: a task's spawn, a parallel_for's join. Without it TSan reports
# the workers' reads of what the spawning thread wrote as races.
# scripts/tsan.sh calls this once and then links against DIR/install.
#
#   scripts/tsan-tbb.sh [DIR]
# Needs: dpkg-dev (build-essential has it) and a deb-src entry; as root it
# adds one for the configured Debian mirrors when apt has none.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-tsan-tbb}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
config="$dir/install/lib/cmake/TBB/TBBConfig.cmake"
[ -f "$config" ] && { echo "tsan-tbb.sh: $dir/install already built"; exit 0; }

version=$(dpkg-query -W -f='${Version}' libtbb-dev)
fetch() { (cd "$dir" && apt-get source -q --download-only "onetbb=$version" >/dev/null 2>&1); }
if ! fetch; then
  [ "$(id -u)" -eq 0 ] || { echo "tsan-tbb.sh: no deb-src entry for onetbb $version, and not root to add one" >&2; exit 2; }
  src=/etc/apt/sources.list.d/gr1x-deb-src.sources
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources >"$src"
  else
    sed -n 's/^deb /deb-src /p' /etc/apt/sources.list >"${src%.sources}.list"
  fi
  apt-get update -q >/dev/null
  fetch || { echo "tsan-tbb.sh: apt-get source onetbb=$version failed" >&2; exit 2; }
fi
rm -rf "$dir/src"
dpkg-source -q -x "$dir"/onetbb_*.dsc "$dir/src" >/dev/null
cmake -S "$dir/src" -B "$dir/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_SANITIZE=thread \
      -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF \
      -DCMAKE_INSTALL_PREFIX="$dir/install" >/dev/null
# TBB's own sources warn under TSan (atomic_thread_fence); keep the log.
cmake --build "$dir/build" -j"$(nproc)" --target tbb >"$dir/build.log" 2>&1 ||
  { tail -40 "$dir/build.log" >&2; echo "tsan-tbb.sh: building oneTBB failed ($dir/build.log)" >&2; exit 1; }
cmake --install "$dir/build" >/dev/null
echo "tsan-tbb.sh: oneTBB $version with -fsanitize=thread in $dir/install"
