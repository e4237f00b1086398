#!/usr/bin/env bash
# Installs what sonarvision needs on Debian 12 (idempotent: only missing packages are installed)
# and configures + builds the Release tree in build/.
set -euo pipefail
cd "$(dirname "$0")/.."

# weka and a JDK are the oracle of the Weka tests (java runs tests/weka/JavaExpBits.java from
# source, which needs the JDK's compiler).
packages=(
  build-essential cmake ninja-build pkg-config git python3
  clang clang-format libclang-rt-14-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopencv-dev libyaml-cpp-dev libcairo2-dev libcli11-dev nlohmann-json3-dev libeigen3-dev
  weka openjdk-17-jdk-headless libfann-dev zlib1g-dev libzstd-dev libdeflate-dev libboost-dev
  libfastcdr-dev  # bench/cdr_bench only: the ros2 profile writes CDR with its own writer
)
# The ROS 1 bridge (sonarvision_ros) is optional: SONARVISION_ROS=ON (as scripts/test.sh sets)
# adds Debian's ROS 1 packages: roscpp, rosbag, the message headers, and the master and tools
# the tests use (rosmaster, rostopic, rosbag, with the messages' Python modules).
ros="${SONARVISION_ROS:-OFF}"
if [ "$ros" = "ON" ]; then
  packages+=(
    libroscpp-dev librosbag-dev libstd-msgs-dev libsensor-msgs-dev libgeometry-msgs-dev
    libnav-msgs-dev libtf2-msgs-dev libros-rosgraph-msgs-dev
    python3-rosmaster python3-rostopic python3-rosbag python3-std-msgs python3-sensor-msgs
    python3-geometry-msgs python3-nav-msgs python3-tf2-msgs python3-rosgraph-msgs
  )
fi
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: missing packages and not root; run as root (or install: ${missing[*]})" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSONARVISION_WERROR="${SONARVISION_WERROR:-OFF}" \
  -DSONARVISION_ROS="$ros" ${SONARVISION_UNIT_TESTS:+-DSONARVISION_UNIT_TESTS="$SONARVISION_UNIT_TESTS"} >/dev/null
cmake --build build -j "$(nproc)"
