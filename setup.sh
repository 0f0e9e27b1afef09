#!/usr/bin/env bash
# hoverguard set-up: installs the Debian packages the project needs (only the missing ones,
# after an apt-get update), then configures ./build (Release) and builds the program and the
# installable library; with --tests, everything: the tests, benchmarks and fuzz replays too.
#   ./setup.sh            the program (build/apps/hoverguard) and libhoverguard.so
#   ./setup.sh --tests    all targets, for ctest
set -euo pipefail
cd "$(dirname "$0")"

build_tests=0
for argument in "$@"; do
  case "$argument" in
    --tests) build_tests=1 ;;
    *) echo "setup.sh: unknown argument '$argument' (the only one is --tests)" >&2; exit 2 ;;
  esac
done

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev            # control, dynamics
  libcli11-dev libspdlog-dev nlohmann-json3-dev  # apps, reports
  libplplot-dev plplot-driver-cairo              # PNG figures
  libyaml-cpp-dev libassimp-dev                  # world files and meshes
  libpng-dev                                     # terrain grid files (16-bit PNG)
  libembree-dev libtbb-dev                       # lidar raycasting
  liboctomap-dev libpcl-dev                      # local map, plane extraction
  libboost-dev                                   # lidar noise (Boost.Random, header-only)
  libfcl-dev                                     # ground-truth clearance and collisions
  libgtest-dev libgmock-dev libbenchmark-dev     # tests, benchmarks
  libjs-three                                    # replay pages: three.js r111, inlined
  chromium                                       # tests/report: the pages in headless Chromium
  dpkg-dev file                                  # cpack -G DEB (dpkg-shlibdeps), tests/install
  slurmctld slurmd slurm-client munge python3    # tests/slurm: a real one-node Slurm
  clang-16 libclang-rt-16-dev                    # .ci/run: ASan + UBSan build, libFuzzer harnesses
)

missing=()
for package in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done
if ((${#missing[@]})); then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "setup.sh: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
if ((build_tests)); then
  cmake --build build -j"$(nproc)"
else
  cmake --build build -j"$(nproc)" --target hoverguard hoverguard_shared
fi
