#!/usr/bin/env bash
# Installs the Debian packages aegsbfn needs to build everything and run
# its tests, examples and benchmarks, on Debian 12.
set -euo pipefail
# Root installs directly (as CI and a fresh machine do); anyone else goes
# through sudo.
if [ "$(id -u)" -ne 0 ]; then
  exec sudo bash "$0" "$@"
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends \
  build-essential cmake clang-14 libclang-rt-14-dev \
  libeigen3-dev libsimbody-dev catch2 libbenchmark-dev \
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev liburdfdom-tools liburdfdom-dev
