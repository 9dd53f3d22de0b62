#!/usr/bin/env bash
# Installs the Debian packages gr1x builds against, only those that are missing.
set -euo pipefail
pkgs=(build-essential cmake libtbb-dev libeigen3-dev libgraphblas-dev
      libbenchmark-dev libgtest-dev nlohmann-json3-dev python3-matplotlib
      librsvg2-bin libpng-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
