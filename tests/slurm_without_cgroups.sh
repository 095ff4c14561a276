#!/usr/bin/env bash
# The one-node Slurm test where no cgroup filesystem is mounted, as in a container or a
# chroot (ctest: slurm_without_cgroups): tests/slurm_one_node.sh run in a private mount
# namespace with /sys/fs/cgroup unmounted. The test cluster must need no cgroup
# (scripts/slurm/one_node_cluster.sh names its cgroup plugin so that slurmd does not look).
# Skips (exit 77, with the reason) where a mount namespace cannot be made: not root, or no
# unshare(1) permission.
# Usage: tests/slurm_without_cgroups.sh SPMTWIN
set -euo pipefail
spmtwin=$(realpath "${1:?usage: slurm_without_cgroups.sh SPMTWIN}")
here=$(cd "$(dirname "$0")" && pwd)
skip() { echo "slurm_without_cgroups: SKIPPED: $*"; exit 77; }
[[ $(id -u) == 0 ]] || skip "needs root to make a private mount namespace"
command -v unshare >/dev/null || skip "unshare(1) is not installed (util-linux)"
unshare -m true 2>/dev/null || skip "this machine refuses a private mount namespace (unshare -m)"
exec unshare -m bash -c '
  if mountpoint -q /sys/fs/cgroup; then
    umount -R /sys/fs/cgroup || { echo "slurm_without_cgroups: cannot unmount /sys/fs/cgroup" >&2; exit 1; }
  fi
  ! mountpoint -q /sys/fs/cgroup || { echo "slurm_without_cgroups: /sys/fs/cgroup still mounted" >&2; exit 1; }
  echo "slurm_without_cgroups: /sys/fs/cgroup unmounted in this mount namespace"
  exec "$0" "$1"' "$here/slurm_one_node.sh" "$spmtwin"
