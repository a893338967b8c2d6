#!/usr/bin/env bash
# Installs every build, run and test dependency from Debian's packages (run as root).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends \
  ca-certificates cmake g++ make pkg-config \
  libeigen3-dev libsuitesparse-dev libopenblas0-pthread coinor-libipopt-dev \
  libopenmesh-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev liblbfgspp-dev \
  qt6-base-dev libqt6opengl6-dev libgl-dev \
  libocct-data-exchange-dev libocct-modeling-algorithms-dev libocct-foundation-dev libtbb-dev \
  libdxflib-dev nlohmann-json3-dev libcli11-dev libpng-dev \
  libgtest-dev libgmock-dev libbenchmark-dev \
  xvfb xauth libgl1-mesa-dri \
  pybind11-dev python3-dev python3-numpy \
  munge slurmctld slurmd slurm-client python3-distributed python3-pandas \
  clang libclang-rt-14-dev universal-ctags
