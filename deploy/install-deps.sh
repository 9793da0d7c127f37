#!/usr/bin/env bash
# Installs the Debian packages focusdepth needs, only those missing. Idempotent; silent when nothing is missing.
set -euo pipefail

packages=(
  cmake g++ make pkg-config clang-format
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libssl-dev openssl
  libopencv-dev opencv-doc
  libaravis-dev aravis-tools aravis-tools-cli
  libusb-1.0-0-dev umockdev libumockdev-dev
  libeigen3-dev libceres-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  python3-numpy python3-opencv python3-pywt python3-yaml
  iproute2 util-linux procps
  linux-perf  # tests/bench/pipeline: run_throughput.sh PERF_DIR=..., perf_groups.py
  cyclonedds-dev cyclonedds-tools
  nodejs  # with its npm: tests/interop/mcap (the MCAP project's reader, npm ci by test_record_mcap.sh)
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
((${#missing[@]} == 0)) && exit 0

echo "install-deps: installing ${missing[*]}"
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
