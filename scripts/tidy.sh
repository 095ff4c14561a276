#!/usr/bin/env bash
# clang-tidy-14 with the checks of .clang-tidy over spmtwin's sources, as they compile in a
# build's compile database (CMAKE_EXPORT_COMPILE_COMMANDS, on in spmtwin's CMakeLists.txt).
# Usage: scripts/tidy.sh [BUILD_DIR [FOLDER...]]   (default: build src io)
# Exit 0 when no check finds anything, 1 with the findings, 2 when the tools or the compile
# database are missing. ~10 min on 2 cores for src/ and io/: not part of ctest
# (docs/testing.md, "Code checks"). SPMTWIN_TIDY_JOBS sets the parallel jobs (default: nproc).
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$src/build}
shift || true
folders=("$@")
((${#folders[@]} > 0)) || folders=(src io)

tidy=$(command -v clang-tidy-14 || command -v clang-tidy || true)
[[ -n "$tidy" ]] || { echo "tidy: no clang-tidy-14 on the PATH (scripts/setup.sh installs it)" >&2; exit 2; }
database="$build/compile_commands.json"
[[ -f "$database" ]] || {
  echo "tidy: no $database: configure a build first (cmake -S . -B build -G Ninja)" >&2; exit 2; }

# The database's sources under the folders (generated sources, in the build folder, left out).
pattern="^$src/($(IFS='|'; echo "${folders[*]}"))/"
mapfile -t files < <(python3 -c '
import json, re, sys
seen = set()
for entry in json.load(open(sys.argv[1])):
    path = entry["file"]
    if not path.startswith("/"):
        path = entry["directory"] + "/" + path
    if re.match(sys.argv[2], path) and path not in seen:
        seen.add(path)
        print(path)' "$database" "$pattern" | LC_ALL=C sort)
((${#files[@]} > 0)) || { echo "tidy: no source of ${folders[*]} in $database" >&2; exit 2; }

echo "tidy: $("$tidy" --version | grep -m1 version | sed 's/^ *//') over ${#files[@]} sources of ${folders[*]/%//}" >&2
log=$(mktemp /tmp/spmtwin_tidy.XXXXXX)
trap 'rm -f "$log"' EXIT
status=0
printf '%s\0' "${files[@]}" |
  xargs -0 -P "${SPMTWIN_TIDY_JOBS:-$(nproc)}" -n 2 "$tidy" -p "$build" --quiet > "$log" 2>&1 || status=$?
# clang-tidy prints "N warnings generated." for what the filters hid: only findings matter.
findings=$(grep -cE '(warning|error): .*\[[a-z0-9.,-]+\]$' "$log" || true)
if ((status != 0 || findings > 0)); then
  grep -vE '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$|^Suppressed [0-9]+ warnings|^Use -header-filter|^Use -system-headers' "$log" || true
  echo "tidy: FAILED: $findings finding(s) (exit $status)" >&2
  exit 1
fi
echo "tidy: no finding in ${#files[@]} sources" >&2
