#!/usr/bin/env bash
# Runs every experiment of the paper in the twin and writes report/README.md with the
# tables beside the paper's and the figures (Table 1: timing; Table 2 and Figures 10-11:
# the pinned self-rotation experiment on the nominal device and on the paper_device preset,
# Monte Carlo over seeds at three cuts in theta, the sensitivity and one-source tables;
# Figure 7: dexterity maps; the sweeps; haptics; the accuracy regression; Table 2 predicted over a
# population of devices and on one device out of sample). Takes ~30 minutes on 2 cores.
# Usage: scripts/reproduce_paper.sh [SEEDS]   (Monte Carlo seeds, default 20)
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-20}
spmtwin=build/apps/spmtwin
python=/usr/bin/python3   # Debian's, with matplotlib
scripts/setup.sh
scripts/build.sh
report=report
rm -rf "$report"
mkdir -p "$report"

echo "reproduce: machine" >&2
{
  model=$(grep -m1 "model name" /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
  echo "$model, $(nproc) cores, $(grep -m1 MHz /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//') MHz;" \
       "$(g++ --version | head -1); $(. /etc/os-release && echo "$PRETTY_NAME"); $(date -u +%Y-%m-%d)"
} > "$report/machine.txt"

echo "reproduce: Table 2, Figures 10-11 (the pinned experiment, nominal and paper_device)" >&2
$spmtwin run sim/scenarios/pinned_self_rotation.yaml --out "$report/pinned" --quiet
$spmtwin run sim/scenarios/paper_table2.yaml --out "$report/paper_device_run" --quiet
$python scripts/plot_pinned.py "$report/pinned/log.csv" "$report/figure10_orientation.png" \
  "$report/figure11_error_distributions.png" --title "Error distributions, nominal device (Figure 11)"
$python scripts/plot_pinned.py "$report/paper_device_run/log.csv" "$report/figure10_paper_device.png" \
  "$report/figure11_paper_device.png" --against zero --title "Error distributions, paper_device (Figure 11)"

echo "reproduce: Monte Carlo studies over $seeds seeds (Table 2 at three cuts, sensitivity, one source at a time)" >&2
$python scripts/paper_device_studies.py "$report" --seeds "$seeds"

echo "reproduce: Table 2 predicted (400 devices as the parts allow, each error source removed in turn)" >&2
$python scripts/paper_population.py --out "$report/population" 2> "$report/population.log"
echo "reproduce: Table 2 on one device, fitted on some trials and judged on others (~8 minutes)" >&2
# Exit 1 is its verdict (the held-out figures miss the paper's bands), written in the report; any
# other failure stops the reproduction.
verdict=0
SPMTWIN=$spmtwin $python scripts/fit_one_paper_device.py --out "$report/one_device" 2> "$report/one_device.log" || verdict=$?
[[ $verdict -le 1 ]] || { echo "reproduce: fit_one_paper_device.py failed (exit $verdict): $report/one_device.log" >&2; exit "$verdict"; }

echo "reproduce: sweeps (the theta2B encoder; the tele-operation chain's control rate)" >&2
$spmtwin sweep sweeps/theta2B_encoder.yaml --jobs "$(nproc)" --out "$report/sweep_theta2B" 2> "$report/sweep_theta2B.log"
$spmtwin merge "$report"/sweep_theta2B/sweep_*_of_1.csv --out "$report/sweep_theta2B.json" 2>/dev/null
$python scripts/plot_sweep.py "$report/sweep_theta2B.json" "$report/sweep_theta2B_plots" \
  --figures methods.serial.phi_error_std_rad methods.serial.phi_error_mean_abs_rad \
  --mark sensors.joints.theta2B.counts_per_rev=4096 sensors.joints.theta2B.noise_deg=0.03 --scale x=57.29578 --label deg > /dev/null
$spmtwin sweep sweeps/teleop_control_rate.yaml --jobs "$(nproc)" --out "$report/sweep_teleop" 2> "$report/sweep_teleop.log"
$spmtwin merge "$report"/sweep_teleop/sweep_*_of_1.csv --out "$report/sweep_teleop.json" 2>/dev/null
$python scripts/plot_sweep.py "$report/sweep_teleop.json" "$report/sweep_teleop_plots" \
  --figures teleop.tracking_rms_deg teleop.tip_tracking_rms_m > /dev/null

echo "reproduce: haptics (palpation; the delay x stiffness x scale x passivity sweep; TDPN and wave at 50 ms)" >&2
$spmtwin run sim/scenarios/haptic_palpation.yaml --out "$report/haptic_palpation" --quiet
$python scripts/plot_haptics.py "$report/haptic_palpation/log.csv" "$report/haptic_palpation_forces.png" > /dev/null
$spmtwin sweep sweeps/haptic_delay_sweep.yaml --jobs "$(nproc)" --out "$report/sweep_haptic" 2> "$report/sweep_haptic.log"
$spmtwin merge "$report"/sweep_haptic/sweep_*_of_1.csv --out "$report/sweep_haptic.json" 2>> "$report/sweep_haptic.log"
# The issue's delay target, one run per passivity layer: 2000 N/m, 50 ms each way, scale 0.5.
for layer in tdpn wave; do
  $spmtwin run sim/scenarios/haptic_palpation.yaml --out "$report/haptic_delay_$layer" --quiet \
    --set tissue.stiffness_N_per_m=2000 --set 'controllers[1].params.delay_s=0.05' \
    --set 'controllers[1].params.force_feedback.scale=0.5' \
    --set "controllers[1].params.passivity={method: $layer}" --set 'snapshots.times_s=[]'
  $python scripts/plot_haptics.py "$report/haptic_delay_$layer/log.csv" "$report/haptic_delay_$layer.png" \
    --title "2000 N/m, 50 ms each way, scale 0.5, passivity: $layer" > /dev/null
done

echo "reproduce: Figure 7 (dexterity)" >&2
$spmtwin dexterity --out "$report/dexterity" 2> "$report/dexterity.log"
$python scripts/plot_dexterity.py "$report/figure7_dexterity.png" "$report"/dexterity/dexterity_phi-50.csv \
  "$report"/dexterity/dexterity_phi+0.csv "$report"/dexterity/dexterity_phi+50.csv

echo "reproduce: Table 1 (timing)" >&2
build/bench/fkm_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$report/benchmark.json" --benchmark_out_format=json > /dev/null

echo "reproduce: accuracy regression" >&2
$spmtwin check sim/scenarios/regression.yaml --thresholds tests/data/accuracy_thresholds.yaml \
  --out "$report/regression" 2> "$report/regression.txt"

$python scripts/write_report.py "$report"
echo "reproduce: wrote $report/README.md" >&2
