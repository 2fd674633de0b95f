#!/usr/bin/env bash
# One-node Slurm integration test of `sumi batch JOB --slurm` (docs/batch.md).
#
# Installs slurm-wlm and munge if missing (apt-get, needs root), starts munged (unless one
# already answers) and a slurmctld + slurmd whose config, state, spool, logs and pid files
# live in a temporary folder, submits a small job as 4 shard tasks and a merge job, waits
# for the merge, renders the same job in one process and checks that the two output folders
# (manifest.jsonl included, slurm/ and the shard manifests excluded) are byte-identical.
# The daemons it started are stopped by their pid files on exit.
#
# Usage: tools/slurm/test.sh [SUMI_BIN]
#   SUMI_BIN (argument or environment): the sumi binary; default: `cargo build` and
#   target/debug/sumi. SUMI_SHARED_ASSETS: the shared assets (default ../shared/assets);
#   without them the job renders assets/demo.glb only. SLURM_TEST_TIMEOUT: seconds to wait
#   for the merge job (default 240). SLURM_TEST_KEEP=1 keeps the temporary folder.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
start=$SECONDS

say() { echo "slurm test: $*" >&2; }
fail() {
  echo "slurm test: FAILED: $*" >&2
  exit 1
}

# --- packages ------------------------------------------------------------------------
missing=()
for pkg in slurm-wlm munge; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done
if ((${#missing[@]})); then
  [ "$(id -u)" -eq 0 ] || fail "installing ${missing[*]} needs root"
  say "installing ${missing[*]}"
  apt-get update -qq >/dev/null || fail "apt-get update"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null || fail "apt-get install ${missing[*]}"
fi
for tool in munged munge unmunge slurmctld slurmd sbatch sinfo scontrol scancel; do
  command -v "$tool" >/dev/null || fail "$tool is not on PATH after installing slurm-wlm and munge"
done

# --- the sumi binary -----------------------------------------------------------------
sumi=${1:-${SUMI_BIN:-}}
if [ -z "$sumi" ]; then
  cargo build --quiet -p sumi --bin sumi || fail "cargo build"
  sumi=target/debug/sumi
fi
[ -x "$sumi" ] || fail "$sumi is not an executable"
sumi=$(realpath "$sumi")

# --- cleanup -------------------------------------------------------------------------
tmp=$(mktemp -d /tmp/sumi-slurm-test.XXXXXX)
chmod 755 "$tmp"
started_munge=""
jobs_to_cancel=()

stop_pid_file() { # pid file, name
  [ -s "$1" ] || return 0
  local pid
  pid=$(cat "$1")
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 50); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.2
  done
  say "$2 (pid $pid) did not stop; killing it"
  kill -9 "$pid" 2>/dev/null || true
}

cleanup() {
  local status=$?
  set +e
  if ((${#jobs_to_cancel[@]})) && [ -s "$tmp/slurmctld.pid" ]; then
    scancel "${jobs_to_cancel[@]}" 2>/dev/null
    sleep 1
  fi
  stop_pid_file "$tmp/slurmd.pid" slurmd
  stop_pid_file "$tmp/slurmctld.pid" slurmctld
  [ -n "$started_munge" ] && stop_pid_file "$started_munge" munged
  if [ "$status" -ne 0 ] || [ "${SLURM_TEST_KEEP:-0}" = 1 ]; then
    say "kept $tmp"
  else
    rm -rf "$tmp"
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

show_logs() {
  for f in "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/out-slurm/slurm/*.log; do
    [ -f "$f" ] || continue
    echo "--- $f (last 20 lines)" >&2
    tail -n 20 "$f" >&2
  done
}

# --- munge ---------------------------------------------------------------------------
if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  say "using the munged already running"
else
  getent passwd munge >/dev/null || fail "no munge user (the munge package creates it)"
  install -d -o munge -g munge -m 700 /etc/munge /var/lib/munge /var/log/munge
  install -d -o munge -g munge -m 755 /run/munge
  if [ ! -s /etc/munge/munge.key ]; then
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  chown munge:munge /etc/munge/munge.key
  chmod 400 /etc/munge/munge.key
  rm -f /run/munge/munged.pid
  runuser -u munge -- munged --pid-file=/run/munge/munged.pid || fail "munged did not start"
  started_munge=/run/munge/munged.pid
  for _ in $(seq 50); do
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
    sleep 0.1
  done
  munge -n | unmunge >/dev/null || fail "munge does not answer"
fi

# --- slurm ---------------------------------------------------------------------------
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
port=$((20000 + $$ % 20000))
while ! port_free "$port" || ! port_free $((port + 1)); do port=$((port + 2)); done
host=$(hostname -s)
mkdir -p "$tmp/state" "$tmp/spool"
cat >"$tmp/slurm.conf" <<EOF
ClusterName=sumitest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
AuthType=auth/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start ($tmp/slurmctld.log)"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start ($tmp/slurmd.log)"
for _ in $(seq 60); do
  [ "$(sinfo -h -N -o %T 2>/dev/null)" = idle ] && break
  sleep 0.5
done
[ "$(sinfo -h -N -o %T 2>/dev/null)" = idle ] || {
  show_logs
  fail "the node is not idle after 30 s: $(sinfo -h -N -o '%T %E' 2>&1)"
}
say "slurm up on $host (ports $port, $((port + 1))) after $((SECONDS - start)) s"

# --- the job -------------------------------------------------------------------------
shared=${SUMI_SHARED_ASSETS:-$root/../shared/assets}
models=("$root/assets/demo.glb")
if [ -f "$shared/mtoon-cube/cube.gltf" ] && [ -f "$shared/vrm0/Godette_vrm_v4.vrm" ]; then
  models=("$(realpath "$shared/mtoon-cube/cube.gltf")" "$(realpath "$shared/vrm0/Godette_vrm_v4.vrm")")
else
  say "no shared assets in $shared: rendering assets/demo.glb only"
fi
write_job() { # file, output folder
  {
    printf 'version = 1\noutput = "%s"\nsize = [64, 64]\n' "$2"
    printf 'layers = ["depth", "normal"]\nnormalize = "unit-box"\npng = true\n'
    for m in "${models[@]}"; do printf '\n[[models]]\npath = "%s"\n' "$m"; done
    printf '\n[[views]]\norbit = { count = 2, elevation = 10.0 }\n'
  } >"$1"
}
write_job "$tmp/job-slurm.toml" out-slurm
write_job "$tmp/job-single.toml" out-single
export SUMI_CACHE_DIR=$tmp/cache
items=$((${#models[@]} * 2))

# --- submit and wait -----------------------------------------------------------------
"$sumi" batch "$tmp/job-slurm.toml" --slurm --tasks 4 >"$tmp/submit.txt" 2>"$tmp/submit.err" ||
  fail "sumi batch --slurm: $(cat "$tmp/submit.err")"
array=$(sed -n 's/^array job \([0-9]*\):.*/\1/p' "$tmp/submit.txt")
merge=$(sed -n 's/^merge job \([0-9]*\):.*/\1/p' "$tmp/submit.txt")
if [ -z "$array" ] || [ -z "$merge" ]; then
  fail "no job ids in the output of --slurm: $(cat "$tmp/submit.txt")"
fi
jobs_to_cancel=("$array" "$merge")
say "submitted array job $array and merge job $merge"

state_of() { scontrol -o show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'; }
deadline=$((SECONDS + ${SLURM_TEST_TIMEOUT:-240}))
while :; do
  state=$(state_of "$merge")
  case "$state" in
  COMPLETED) break ;;
  FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE)
    show_logs
    fail "merge job $merge ended $state"
    ;;
  esac
  if scontrol -o show job "$merge" 2>/dev/null | grep -q 'Reason=DependencyNeverSatisfied'; then
    show_logs
    fail "a task of array job $array failed; merge job $merge will never run: $(scontrol -o show job "$array" | sed -n 's/.*\(JobId=[0-9]*\).*\(ArrayTaskId=[0-9]*\).*\(JobState=[A-Z_]*\).*/\1 \2 \3/p' | tr '\n' ' ')"
  fi
  if ((SECONDS > deadline)); then
    show_logs
    fail "merge job $merge is still ${state:-unknown} after ${SLURM_TEST_TIMEOUT:-240} s"
  fi
  sleep 1
done
jobs_to_cancel=()
tasks_done=$(scontrol -o show job "$array" | grep -c 'JobState=COMPLETED' || true)
[ "$tasks_done" -eq 4 ] || fail "$tasks_done of the 4 array tasks completed"
say "4 shard tasks and the merge done after $((SECONDS - start)) s"

# --- compare with one process --------------------------------------------------------
"$sumi" batch "$tmp/job-single.toml" 2>"$tmp/single.log" || fail "the single-process run: $(tail -n 3 "$tmp/single.log")"
ok=$(grep -c '"status":"ok"' "$tmp/out-slurm/manifest.jsonl" || true)
[ "$ok" -eq "$items" ] || fail "the merged manifest lists $ok ok items, expected $items"
diff -r --exclude=slurm --exclude='manifest.shard-*' "$tmp/out-slurm" "$tmp/out-single" >&2 ||
  fail "the Slurm outputs differ from the single-process run's"
files=$(find "$tmp/out-single" -type f | wc -l)
say "ok: $items items ($files files, manifest.jsonl included) byte-identical to one process, $((SECONDS - start)) s in all"
