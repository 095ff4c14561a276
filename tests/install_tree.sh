#!/usr/bin/env bash
# The CMake package as a user meets it (ctest: install_tree): installs the build into a
# temporary prefix, builds a project outside spmtwin against it (find_package(spmtwin),
# spmtwin::kinematics: the classic FKM at home; the consumer sets no C++ standard, the target
# carries C++20), builds the example controller plugin
# against the installed plugin API and runs it in a scenario with the installed spmtwin and
# models; then builds the kinematics alone (-DSPMTWIN_WITH_MUJOCO=OFF: Eigen only), installs
# it and builds the same consumer against that.
# Usage: tests/install_tree.sh BUILD_DIR GENERATOR
set -euo pipefail
build=$(realpath "${1:?usage: install_tree.sh BUILD_DIR GENERATOR}") generator=${2:-Ninja}
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d /tmp/spmtwin_install.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "install_tree: FAILED: $*" >&2; [[ -f "$work/log.txt" ]] && tail -30 "$work/log.txt" >&2; exit 1; }
step() { echo "install_tree: $*" >&2; }

step "cmake --install into $work/prefix"
cmake --install "$build" --prefix "$work/prefix" > "$work/log.txt" 2>&1 || fail "cmake --install"
for f in bin/spmtwin lib/spmtwin/libspmtwin_render.so lib/cmake/spmtwin/spmtwinConfig.cmake \
         include/spmtwin/src/fkm/fkm_solver.h include/spmtwin/sim/controller.h \
         share/spmtwin/models/master.xml share/spmtwin/docs/CONVENTIONS.md; do
  [[ -e "$work/prefix/$f" ]] || fail "the install has no $f"
done

consumer() {  # PREFIX BINARY
  cmake -S "$src/tests/external/kinematics_consumer" -B "$2" -G "$generator" \
    -DCMAKE_PREFIX_PATH="$1" >> "$work/log.txt" 2>&1 || fail "configure the consumer against $1"
  cmake --build "$2" >> "$work/log.txt" 2>&1 || fail "build the consumer against $1"
  "$2/kinematics_consumer" || fail "the consumer built against $1"
}
step "an external project on spmtwin::kinematics"
consumer "$work/prefix" "$work/consumer"

step "the example plugin against the installed plugin API, run by the installed spmtwin"
cmake -S "$src/examples/joint_damping" -B "$work/plugin" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >> "$work/log.txt" 2>&1 || fail "configure the plugin"
cmake --build "$work/plugin" >> "$work/log.txt" 2>&1 || fail "build the plugin"
cat > "$work/plugin_run.yaml" <<YAML
duration_s: 0.5
model: $work/prefix/share/spmtwin/models/master.xml
hand: {kind: random, seed: 1, segment_s: 0.5}
controllers:
  - plugin: $work/plugin/libspmtwin_joint_damping.so
    params: {damping_Nms_per_rad: 0.01}
YAML
"$work/prefix/bin/spmtwin" run "$work/plugin_run.yaml" --out "$work/plugin_out" --quiet \
  >> "$work/log.txt" 2>&1 || fail "the installed spmtwin running the plugin"
grep -q '"joint_damping"' "$work/plugin_out/summary.json" || fail "the plugin's summary entry is missing"
grep -q '"status": "ok"' "$work/plugin_out/summary.json" || fail "the plugin run's status is not ok"

step "the kinematics alone (SPMTWIN_WITH_MUJOCO=OFF), installed, and the consumer on it"
cmake -S "$src" -B "$work/kin_build" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DSPMTWIN_WITH_MUJOCO=OFF -DSPMTWIN_BUILD_TESTS=OFF >> "$work/log.txt" 2>&1 ||
  fail "configure the kinematics alone"
cmake --build "$work/kin_build" >> "$work/log.txt" 2>&1 || fail "build the kinematics alone"
cmake --install "$work/kin_build" --prefix "$work/kin_prefix" >> "$work/log.txt" 2>&1 || fail "install the kinematics alone"
[[ ! -e "$work/kin_prefix/bin/spmtwin" && ! -e "$work/kin_prefix/lib/libspmtwin_sim.a" ]] ||
  fail "the kinematics-only install has MuJoCo parts"
grep -q "mujoco" "$work/kin_prefix/lib/cmake/spmtwin/spmtwinTargets.cmake" &&
  fail "the kinematics-only package names MuJoCo"
consumer "$work/kin_prefix" "$work/kin_consumer"
echo "install_tree: passed: find_package(spmtwin) with and without MuJoCo; the plugin built against the install ran" >&2
