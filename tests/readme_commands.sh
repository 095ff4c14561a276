#!/usr/bin/env bash
# Every fenced ```sh block of README.md, run as written (ctest: readme_commands), in a fresh
# copy of the repository's tracked files with the build's programs at build/ (so that nothing
# is rebuilt) and HOME in a temporary folder (the install command writes there). Each block
# runs as one bash script with -euo pipefail; the test fails at the first block that fails,
# with its output. Left out, each said so in the output:
#   scripts/run_default.sh, scripts/test.sh   setup + build + the default job / the whole
#                                             suite: what .ci/run itself runs
#   scripts/reproduce_paper.sh                minutes of Monte Carlo (ctest runs each of its
#                                             experiments: paper_experiments_test)
#   scripts/slurm/submit_sweep.sh             needs a Slurm cluster (ctest slurm_one_node
#                                             runs its scripts on a one-node cluster)
# Usage: tests/readme_commands.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$(realpath "${1:?usage: readme_commands.sh SOURCE_DIR BUILD_DIR}")
build=$(realpath "${2:?usage: readme_commands.sh SOURCE_DIR BUILD_DIR}")
fail() { echo "readme_commands: FAILED: $*" >&2; exit 1; }
git -C "$src" rev-parse --git-dir >/dev/null 2>&1 || fail "$src is not a git checkout"
[[ -x "$build/apps/spmtwin" ]] || fail "$build/apps/spmtwin is not built"

work=$(mktemp -d /tmp/spmtwin_readme.XXXXXX)
trap 'rm -rf "$work"' EXIT
repo=$work/repo
mkdir -p "$repo" "$work/home"
# The tracked files as they are now (a clone of the working tree, with its edits).
(cd "$src" && git ls-files -z | tar --null -T - -cf -) | tar -C "$repo" -xf -
# build/: the build's own entries, except examples/ (the README configures it itself).
mkdir "$repo/build"
for entry in "$build"/* "$build"/.ninja_*; do
  [[ -e "$entry" ]] || continue
  name=$(basename "$entry")
  [[ "$name" == examples ]] && continue
  ln -s "$entry" "$repo/build/$name"
done

skipped='^(scripts/run_default\.sh|scripts/test\.sh|scripts/reproduce_paper\.sh|scripts/slurm/submit_sweep\.sh)'
awk -v dir="$work" '
  /^```sh[[:space:]]*$/ { n++; file = sprintf("%s/block_%02d.sh", dir, n); printf "" > file; inside = 1; next }
  /^```/ { if (inside) close(file); inside = 0; next }
  inside { print >> file }
' "$src/README.md"
blocks=("$work"/block_*.sh)
[[ -e "${blocks[0]}" ]] || fail "README.md has no \`\`\`sh block"

cd "$repo"
ran=0 left_out=0
for block in "${blocks[@]}"; do
  name=$(basename "$block" .sh)
  while IFS= read -r line; do
    echo "readme_commands: $name: left out (see tests/readme_commands.sh): $line"
    left_out=$((left_out + 1))
  done < <(grep -E "$skipped" "$block" || true)
  grep -vE "$skipped" "$block" > "$block.run" || true
  grep -qvE '^[[:space:]]*(#.*)?$' "$block.run" || continue  # nothing left to run
  start=$(date +%s.%N)
  if ! HOME=$work/home bash -euo pipefail "$block.run" > "$work/$name.log" 2>&1; then
    echo "readme_commands: $name failed; it was:" >&2
    cat "$block.run" >&2
    echo "--- its output (last 30 lines):" >&2
    tail -30 "$work/$name.log" >&2
    fail "$name of README.md"
  fi
  printf 'readme_commands: %s passed in %.1f s: %s\n' "$name" \
    "$(echo "$(date +%s.%N) - $start" | bc)" "$(grep -vE '^[[:space:]]*(#|$)' "$block.run" | head -1 | cut -c1-90)"
  ran=$((ran + 1))
done
echo "readme_commands: passed: $ran blocks of README.md run as written, $left_out lines left out"
