#!/usr/bin/env bash
# What images cost a run: the default scenario with no images, with its 10 snapshots and with
# a 300-frame video (30 fps, one camera, 640x480), each run REPEATS times, the programs given
# run alternately (before/after side by side on a shared machine). Prints, per program and
# case, the medians of CPU time (user + sys of the process and its ffmpeg), wall time and
# max RSS, from /usr/bin/time.
#
#   scripts/render_cost.sh [-n REPEATS] [-s 'KEY=VALUE ...'] SPMTWIN...
#   scripts/render_cost.sh -n 5 /tmp/before/apps/spmtwin build/apps/spmtwin
set -euo pipefail
repeats=5
extra=()
while getopts "n:s:" option; do
  case $option in
    n) repeats=$OPTARG ;;
    s) for setting in $OPTARG; do extra+=(--set "$setting"); done ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || { echo "usage: $0 [-n REPEATS] [-s 'KEY=VALUE ...'] SPMTWIN..." >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
scenario=$root/sim/scenarios/default.yaml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The settings of each case.
case_args() {
  case $1 in
    none) args=(--set 'snapshots.times_s=[]') ;;
    snapshots) args=() ;;
    video) args=(--set 'snapshots.times_s=[]' --set 'video={fps: 30, cameras: [oblique], size: [640, 480]}') ;;
  esac
}
echo "$(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, $(date -u +%F)"
for case in none snapshots video; do
  for ((i = 0; i < repeats; i++)); do
    index=0
    for program in "$@"; do
      index=$((index + 1))
      case_args "$case"
      /usr/bin/time -f "%U %S %e %M" -o "$work/time" "$program" run "$scenario" --quiet \
        --overwrite --out "$work/out" "${args[@]}" "${extra[@]}" >/dev/null 2>"$work/err" ||
        { cat "$work/err" >&2; exit 1; }
      echo "$case $index $(cat "$work/time")" >>"$work/all"
    done
  done
done
python3 - "$work/all" "$@" <<'EOF'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
programs = sys.argv[2:]
print(f"{'case':<10} {'program':<40} {'CPU s':>7} {'wall s':>7} {'RSS MB':>7}  (medians of {len(rows) // len(programs) // 3})")
for case in ("none", "snapshots", "video"):
    for index, program in enumerate(programs, 1):
        mine = [r for r in rows if r[0] == case and int(r[1]) == index]
        cpu = statistics.median(float(r[2]) + float(r[3]) for r in mine)
        wall = statistics.median(float(r[4]) for r in mine)
        rss = statistics.median(float(r[5]) / 1024 for r in mine)
        print(f"{case:<10} {program[-40:]:<40} {cpu:7.3f} {wall:7.3f} {rss:7.1f}")
EOF
