#!/usr/bin/env bash
# Installs every Debian package spmtwin needs (Debian 12, as root or with sudo).
# Idempotent: installs only what is missing, so a second run is quick.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev                                  # src/: the kinematics library
  libyaml-cpp-dev libfmt-dev libcli11-dev nlohmann-json3-dev  # io/ and the CLI
  libmujoco-dev libmujoco-samples libqhull-dev   # sim/: MuJoCo 2.2.2 and its tools
  libglvnd-dev                                   # OpenGL headers that MuJoCo's CMake package asks for
  libosmesa6-dev libpng-dev                      # offscreen rendering, PNG output
  libgtest-dev libgmock-dev libbenchmark-dev     # tests and benchmarks
  clang-format clang-tidy                        # ctest formatting (clang-format-14); scripts/tidy.sh
  python3-matplotlib python3-numpy python3-scipy  # plots from the CSV outputs; the fit of the paper_device preset
  pybind11-dev python3-pybind11 python3-dev python3-pytest  # python/: the bindings and their tests
  parallel                                       # GNU parallel: sweeps over local jobs or ssh hosts
  ffmpeg                                         # scenario videos: H.264 MP4 from the rendered frames
  slurmctld slurmd slurm-client munge            # Slurm: the sweep scripts' one-node test cluster
)

missing=()
for package in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$package" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$package")
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo_cmd=()
if ((EUID != 0)); then
  command -v sudo >/dev/null || { echo "setup: run as root (or install sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
