#!/usr/bin/env bash
# The installed package as another project uses it (issue: use hoverguard from other projects):
#  1. `cmake --install` into a scratch prefix; both examples/ configured, built and tested
#     against that prefix only (not the build tree); the control example links nothing but
#     libstdc++/libm/libc (Eigen is header-only): no libhoverguard.so, no PCL;
#  2. bad input: a missing component fails find_package; a missing MISSION fails at configure;
#  3. the installed executable finds its bundled data where it was installed;
#  4. `cpack -G DEB`; its Depends names Debian packages; `dpkg -x` into a scratch root and the
#     default mission flown from there.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR   (exit 0 pass, 1 fail with the reason)
set -euo pipefail
build=$(realpath "$1")
source=$(realpath "$2")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }
step() { echo "== $*"; }

step "install into $scratch/prefix"
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
prefix="$scratch/prefix"
test -f "$prefix/lib/cmake/hoverguard/hoverguardConfigVersion.cmake" || fail "no version file"
test -f "$prefix/include/hoverguard/control/avoidance_law.h" || fail "headers not under include/hoverguard"
test -f "$prefix/share/hoverguard/worlds/missions/forest.yaml" || fail "no bundled missions"
test -f "$prefix/lib/pkgconfig/hoverguard-control.pc" || fail "no pkg-config file"

for example in control_loop mission_test; do
  step "example $example against the installed tree"
  cmake -S "$source/examples/$example" -B "$scratch/$example" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$prefix" >"$scratch/$example.log" 2>&1 ||
    { cat "$scratch/$example.log"; fail "configuring $example"; }
  # Nothing of the build or source tree may be used: the project's paths must not appear.
  if grep -rq -- "$build" "$scratch/$example/CMakeCache.txt" "$scratch/$example"/CMakeFiles/*.cmake 2>/dev/null; then
    fail "$example refers to the build tree $build"
  fi
  cmake --build "$scratch/$example" -j2 >>"$scratch/$example.log" 2>&1 ||
    { cat "$scratch/$example.log"; fail "building $example"; }
  ctest --test-dir "$scratch/$example" --output-on-failure || fail "the tests of $example"
done
if ldd "$scratch/control_loop/control_loop" | grep -Eq 'hoverguard|pcl|embree|octomap|fcl'; then
  ldd "$scratch/control_loop/control_loop"
  fail "the control example links more than Eigen"
fi
test -s "$scratch/mission_test/hoverguard/wall_collision_free.junit.xml" || fail "no JUnit written"
grep -q 'tests="4"' "$scratch/mission_test/hoverguard/wall_collision_free.junit.xml" ||
  fail "the JUnit report does not hold 4 runs"
grep -q '"law":"cbf"' "$scratch/mission_test/hoverguard/wall_collision_free_cbf/runs.jsonl" ||
  fail "LAW cbf was not flown"
step "the control example built with pkg-config instead of CMake"
flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs hoverguard-control) ||
  fail "pkg-config hoverguard-control"
g++ -std=c++17 -O2 "$source/examples/control_loop/main.cc" $flags -o "$scratch/pkg_config_loop" ||
  fail "building with pkg-config's flags: $flags"
"$scratch/pkg_config_loop" || fail "the pkg-config build of the control example"

step "bad input"
mkdir -p "$scratch/bad_component" "$scratch/bad_mission"
cat >"$scratch/bad_component/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.20)
project(bad LANGUAGES CXX)
find_package(hoverguard 0.2 REQUIRED COMPONENTS control warp_drive)
CM
if cmake -S "$scratch/bad_component" -B "$scratch/bad_component/b" -DCMAKE_PREFIX_PATH="$prefix" \
    >"$scratch/bad_component.log" 2>&1; then
  fail "find_package accepted an unknown component"
fi
grep -q 'warp_drive' "$scratch/bad_component.log" || { cat "$scratch/bad_component.log"; fail "the message does not name the component"; }
cat >"$scratch/bad_mission/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.20)
project(bad LANGUAGES CXX)
find_package(hoverguard 0.2 REQUIRED COMPONENTS sim)
enable_testing()
hoverguard_add_mission_test(NAME nothing MISSION no/such/mission.yaml RUNS 3)
CM
if cmake -S "$scratch/bad_mission" -B "$scratch/bad_mission/b" -DCMAKE_PREFIX_PATH="$prefix" \
    >"$scratch/bad_mission.log" 2>&1; then
  fail "a missing MISSION was accepted"
fi
grep -q 'no/such/mission.yaml: no such file' "$scratch/bad_mission.log" ||
  { cat "$scratch/bad_mission.log"; fail "the message does not name the mission file"; }
cat >"$scratch/bad_component/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.20)
project(bad LANGUAGES CXX)
find_package(hoverguard 0.3 REQUIRED COMPONENTS control)
CM
if cmake -S "$scratch/bad_component" -B "$scratch/bad_component/c" -DCMAKE_PREFIX_PATH="$prefix" \
    >/dev/null 2>&1; then
  fail "find_package(hoverguard 0.3) accepted the 0.2 package"
fi

step "the installed executable finds its data"
"$prefix/bin/hoverguard" run --help | grep -q "$prefix/share/hoverguard/worlds/missions/forest.yaml" ||
  fail "the installed hoverguard's default mission is not the installed one"

step "cpack -G DEB"
(cd "$scratch" && cpack -G DEB --config "$build/CPackConfig.cmake" >"$scratch/cpack.log" 2>&1) ||
  { cat "$scratch/cpack.log"; fail "cpack"; }
deb=$(ls "$scratch"/hoverguard_*.deb)
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for needed in libembree libpcl libfcl liboctomap libassimp libyaml-cpp libtbb libeigen3-dev; do
  grep -q "$needed" <<<"$depends" || fail "the .deb does not depend on $needed"
done
dpkg-deb -c "$deb" >"$scratch/deb_contents.txt"  # (grep -q on the pipe would break it)
grep -q './usr/bin/hoverguard$' "$scratch/deb_contents.txt" || fail "the .deb holds no usr/bin/hoverguard"
dpkg -x "$deb" "$scratch/root"
step "the default mission, flown from the extracted package"
(cd "$scratch" && "$scratch/root/usr/bin/hoverguard" run --out "$scratch/flight" --perception oracle) ||
  fail "the default mission from the .deb"
grep -q "$scratch/root/usr/share/hoverguard/worlds" "$scratch/flight/summary.json" ||
  fail "the extracted hoverguard flew a world from elsewhere"
echo "install_test: pass"
