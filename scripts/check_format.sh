#!/usr/bin/env bash
# Checks that every .h/.cc of spmtwin's own folders is as clang-format writes it (the style of
# .clang-format), without changing any file (ctest: formatting).
# Usage: scripts/check_format.sh [ROOT]       ROOT: the source tree (default: this repository)
#        scripts/check_format.sh --self-test   shows that a misformatted file is caught
# Exit 0 when every file is formatted, 1 with the files that are not (and clang-format's
# diagnostics), 77 (ctest's SKIP_RETURN_CODE) when no clang-format-14 or clang-format is on the
# PATH. Fix a file with: clang-format-14 -i FILE. The files: every *.h and *.cc under ROOT but in
# hidden folders and build folders (a top-level build*/ or out/, or any folder holding a
# CMakeCache.txt).
set -euo pipefail

clang_format=""
for candidate in clang-format-14 clang-format; do
  if command -v "$candidate" > /dev/null; then clang_format=$candidate; break; fi
done
if [[ -z "$clang_format" ]]; then
  echo "formatting: SKIPPED: no clang-format-14 (or clang-format) on the PATH; scripts/setup.sh installs it" >&2
  exit 77
fi

# The sources under $1, one a line, relative to it.
sources() {
  (cd "$1" && find . \( -name '.*' -a ! -name . -o -path './build*' -o -path ./out \
      -o -path ./report -o -type d -exec test -e '{}/CMakeCache.txt' \; \) -prune \
      -o -type f \( -name '*.h' -o -name '*.cc' \) -print | sed 's|^\./||' | LC_ALL=C sort)
}

# Checks the sources under $1; prints the misformatted ones; exit 1 if any.
check() {
  local root=$1 count=0 bad=()
  while IFS= read -r file; do
    count=$((count + 1))
    # --style=file: the .clang-format found from the file's folder upwards (ROOT's).
    if ! (cd "$root" && "$clang_format" --style=file --dry-run --Werror "$file") > /dev/null 2>&1; then
      bad+=("$file")
    fi
  done < <(sources "$root")
  if ((count == 0)); then
    echo "formatting: no .h or .cc file under $root" >&2
    return 1
  fi
  if ((${#bad[@]} > 0)); then
    for file in "${bad[@]}"; do
      echo "formatting: $file is not as $clang_format writes it; first differences:"
      (cd "$root" && "$clang_format" --style=file "$file" | diff "$file" - | head -20) || true
    done
    echo "formatting: ${#bad[@]} of $count file(s) not formatted ($clang_format -i FILE fixes one)"
    return 1
  fi
  echo "formatting: all $count files formatted ($($clang_format --version | head -1))"
}

self_test() {
  local here work rc
  here=$(cd "$(dirname "$0")/.." && pwd)
  work=$(mktemp -d /tmp/spmtwin_format.XXXXXX)
  trap 'rm -rf "$work"' RETURN
  cp "$here/.clang-format" "$work/"
  mkdir -p "$work/src" "$work/build/src"
  printf 'int Twice(int x) {\n  if (x > 0) x += 1;\n  return 2 * x;\n}\n' > "$work/src/good.cc"
  # A build folder's files are not spmtwin's: never checked.
  printf 'int   Ignored( int x ){return x;}\n' > "$work/build/src/generated.cc"
  check "$work" > "$work/clean.txt" 2>&1 && rc=0 || rc=$?
  if ((rc != 0)); then
    echo "formatting self-test: FAILED: a formatted tree was refused:"; cat "$work/clean.txt"; return 1
  fi
  # A misformatted copy of a formatted file: the check must fail and name it.
  sed 's/^  return 2 \* x;$/    return 2*x;/' "$work/src/good.cc" > "$work/src/bad.cc"
  check "$work" > "$work/dirty.txt" 2>&1 && rc=0 || rc=$?
  if ((rc != 1)) || ! grep -q '^formatting: src/bad.cc is not' "$work/dirty.txt" ||
     grep -q 'good.cc is not\|generated.cc' "$work/dirty.txt"; then
    echo "formatting self-test: FAILED: the misformatted copy was not caught (exit $rc):"
    cat "$work/dirty.txt"; return 1
  fi
  echo "formatting self-test: ok (a formatted tree passes, a misformatted copy fails, build folders are left out)"
}

if [[ "${1:-}" == "--self-test" ]]; then
  self_test
else
  check "$(cd "${1:-$(dirname "$0")/..}" && pwd)"
fi
