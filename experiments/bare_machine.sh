#!/usr/bin/env bash
# Times the README's two set-up commands on a bare Debian 12: a fresh `debootstrap --variant=minbase
# bookworm` tree (no compiler, no CMake, no Python), entered with chroot, with a clone of this
# repository copied in. Each command runs in its own fresh tree, so the test command's install is
# not helped by the main command's. Needs root, debootstrap (apt-get install debootstrap) and the
# network of a normal Debian mirror; about 12 minutes on a 2-core machine.
# usage: sudo experiments/bare_machine.sh [WORK_DIR]   (default /var/tmp/spsarl-bare)
# Writes experiments/results/bare-machine/timings.md (the figures of docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
[ "$(id -u)" = 0 ] || { echo "bare_machine: needs root (debootstrap, chroot, mount)" >&2; exit 1; }
command -v debootstrap >/dev/null || { echo "bare_machine: apt-get install debootstrap" >&2; exit 1; }
work=${1:-/var/tmp/spsarl-bare}
out=experiments/results/bare-machine/timings.md
repo=$PWD
# Every bind mount under $work, innermost first (the trees are made in a subshell, so the list
# is read from the mount table, not kept in a variable).
cleanup() {
  awk -v w="$work/" 'index($2, w) == 1 {print $2}' /proc/mounts | sort -r | while read -r m; do umount "$m" 2>/dev/null || true; done
}
trap cleanup EXIT

# fresh_tree NAME: a minbase tree with /proc, /sys, /dev bound in and the clone at /root/spsarl.
fresh_tree() {
  local root=$work/$1
  rm -rf "$root" && mkdir -p "$root"
  debootstrap --variant=minbase bookworm "$root" http://deb.debian.org/debian >"$work/$1.debootstrap.log" 2>&1
  # An installed machine has these; a debootstrap tree has neither, and without its host name in
  # /etc/hosts every mpirun waits about 5 s for a DNS lookup of it.
  cp /etc/resolv.conf /etc/hosts "$root/etc/"
  for d in proc sys dev dev/pts dev/shm; do mount --bind "/$d" "$root/$d"; done
  git clone -q "$repo" "$root/root/spsarl"
}

# phases NAME MARKER: the README command under MARKER, each `&&` part timed, inside tree NAME.
phases() {
  cat >"$work/$1/root/phases.sh" <<'SH'
cd /root/spsarl
export HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
cmd=$(sed -n "/<!-- $1 -->/{n;n;p;}" README.md)
start=$SECONDS
IFS='&' read -ra parts <<<"${cmd//&&/&}"
for p in "${parts[@]}"; do
  [ -n "${p// /}" ] || continue
  t=$SECONDS
  bash -c "$p" >>/root/phases.log 2>&1 || { echo "| \`${p# }\` | FAILED after $((SECONDS - t)) s |"; exit 1; }
  echo "| \`$(echo "$p" | sed 's/^ *//; s/ *$//')\` | $((SECONDS - t)) s |"
done
echo "| **total** | **$((SECONDS - start)) s** |"
SH
  chroot "$work/$1" /usr/bin/env -i /bin/bash /root/phases.sh "$2"
}

mkdir -p "$work" "$(dirname "$out")"
{
  echo "# The README's commands on a bare Debian 12"
  echo
  echo "\`experiments/bare_machine.sh\` on $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')),"
  echo "commit $(git rev-parse --short HEAD). Each command in a fresh \`debootstrap --variant=minbase bookworm\` tree."
  echo
  echo "## Main command"
  echo
  echo "| step | wall time |"
  echo "|---|---:|"
  fresh_tree main && phases main main-command
  echo
  echo "## Test command"
  echo
  echo "| step | wall time |"
  echo "|---|---:|"
  fresh_tree test && phases test test-command
} | tee "$out.new"
mv "$out.new" "$out"
echo "bare_machine: wrote $out"
