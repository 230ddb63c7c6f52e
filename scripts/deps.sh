#!/usr/bin/env bash
# Installs the Debian packages gaitcmp needs, only those that are missing, without prompting.
# Usage: scripts/deps.sh [build|test|browser]...   (default: build)
set -euo pipefail

build_pkgs=(cmake g++ make pkg-config libeigen3-dev libcli11-dev nlohmann-json3-dev libfmt-dev
            libtomlplusplus-dev libboost-dev libplplot-dev plplot-driver-cairo libpugixml-dev
            libutfcpp-dev)
# The Python module (built when pybind11 is found) and its tests come with the test packages.
test_pkgs=(libgtest-dev libgmock-dev libbenchmark-dev python3 time pybind11-dev python3-pybind11 python3-numpy
           python3-dev python3-pytest python3-dask python3-distributed)
browser_pkgs=(chromium)

want=()
[ $# -eq 0 ] && set -- build
for kind in "$@"; do
  case "$kind" in
    build) want+=("${build_pkgs[@]}") ;;
    test) want+=("${build_pkgs[@]}" "${test_pkgs[@]}") ;;
    browser) want+=("${browser_pkgs[@]}") ;;
    *) echo "deps.sh: unknown kind '$kind'" >&2; exit 1 ;;
  esac
done

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
echo "deps.sh: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
# --no-install-recommends: libplplot-dev otherwise pulls in Qt, wx and gfortran (about 110 MiB without them).
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
