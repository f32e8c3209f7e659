#!/usr/bin/env bash
# Installs the Debian 12 packages ldem builds, tests and runs with. Idempotent:
# packages already present are skipped, so a second run does nothing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  protobuf-compiler libprotobuf-dev
  libgrpc++-dev protobuf-compiler-grpc
  libeigen3-dev
  librandom123-dev
  libhdf5-dev hdf5-tools
  libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev
  libsqlite3-dev
  # ldemd: metrics, journald, SHA-256/TLS, test certificates
  prometheus-cpp-dev libsystemd-dev openssl
  libssl-dev
  libcli11-dev
  libomp-dev
  libbenchmark-dev
  # the fuzz targets (scripts/run-fuzz.sh): clang's libFuzzer
  clang libfuzzer-14-dev
  # XDMF readers for the sidecar test (replaces python3-vtk9, which has none)
  python3-paraview
  python3-h5py python3-numpy python3-matplotlib python3-grpcio python3-protobuf
  # the Python package python/ldem: results as xarray objects, compare as a DataFrame
  python3-xarray python3-pandas
  # its install test: pip into a venv over these packages
  python3-venv python3-pip
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
