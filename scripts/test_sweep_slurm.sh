#!/usr/bin/env bash
# A sweep as a Slurm job array of 4 shards and a dependent merge job, on a real single-node
# cluster that this script starts from Debian's slurmctld, slurmd and munge (by hand, no
# systemd, everything in a temporary folder, loopback only), gives the table of the same sweep
# run unsharded. Needs root (slurmd runs jobs as their user).
#   bash scripts/test_sweep_slurm.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$(dirname "$0")/.." && pwd)
for c in munged slurmctld slurmd sbatch sinfo squeue; do
  command -v "$c" > /dev/null || { echo "test_sweep_slurm: $c is missing (apt-get install slurmctld slurmd slurm-client munge)" >&2; exit 1; }
done
[ "$(id -u)" -eq 0 ] || { echo "test_sweep_slurm: slurmd needs root" >&2; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/egompc_slurm.XXXXXX")
chmod 755 "$work"  # munged refuses a socket folder that others cannot enter
stop() {
  for p in "$work"/slurmd.pid "$work"/slurmctld.pid "$work"/munged.pid; do
    [ -s "$p" ] && kill "$(cat "$p")" 2> /dev/null || true
  done
  sleep 0.5
  if [ "${keep:-0}" = 1 ]; then echo "kept $work"; else rm -rf "$work"; fi
}
trap stop EXIT
fail() {
  echo "test_sweep_slurm: $*" >&2
  for f in "$work"/*.log "$work"/out/slurm/*.out; do [ -f "$f" ] && { echo "== $f" >&2; tail -20 "$f" >&2; }; done
  exit 1
}

# munge, with its own key and socket.
mkdir -p "$work/munge" "$work/spool" "$work/state"
dd if=/dev/urandom of="$work/munge/key" bs=1024 count=1 status=none
chmod 400 "$work/munge/key"
munged --key-file="$work/munge/key" --socket="$work/munge/socket" --pid-file="$work/munged.pid" \
  --log-file="$work/munged.log" --seed-file="$work/munge/seed" || fail "munged did not start"
munge -S "$work/munge/socket" -n | unmunge -S "$work/munge/socket" > /dev/null || fail "munge does not answer"

host=$(hostname -s)
cat > "$work/slurm.conf" <<CONF
ClusterName=egompc-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
MinJobAge=300
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 1 100); do
  [ "$(sinfo -h -o %T 2> /dev/null | head -1)" = idle ] && break
  sleep 0.2
done
[ "$(sinfo -h -o %T | head -1)" = idle ] || fail "the node never became idle: $(sinfo -h -o '%T %E' 2>&1)"

export EGOMPC="$build/app/egompc"
spec="$src/tests/data/sweeps/small.json"
"$EGOMPC" sweep "$spec" --out "$work/one" --quiet --no-figures
# A folder name with a space, a quote and a '%' (Slurm's pattern character): it reaches egompc
# and Slurm's log names as it is.
out="$work/Bob's results 100%"
bash "$src/scripts/sweep_slurm.sh" "$spec" "$out" 4 | tee "$work/submit.txt"
grep -q 'submitted shards as job' "$work/submit.txt" || fail "sbatch did not submit"
wait_for() {  # $1: a file that must appear; waits until the queue is empty too
  for _ in $(seq 1 600); do
    [ -s "$1" ] && [ -z "$(squeue -h 2> /dev/null)" ] && return 0
    sleep 0.5
  done
  return 1
}
wait_for "$out/results.csv" || fail "no merged results after 300 s; squeue: $(squeue 2>&1)"
# Four array tasks ran, each its own shard, and the merge job ran after them.
test "$(ls "$out/slurm" | grep -c '^shard-[1-4]\.out$')" = 4 || fail "expected 4 shard logs: $(ls "$out/slurm")"
grep -q '^merged           40 of 40 runs' "$out/slurm/merge.out" || fail "the merge job did not merge 40 runs"
python3 "$src/scripts/sweep_results_equal.py" "$work/one/results.csv" "$out/results.csv" || fail "the results differ"
# A failed task run again alone, as the docs advise, runs its own shard: 10 of the 40 runs.
rm -f "$out"/runs/*.json
sbatch --parsable --array=3 --output="$work/again-%a.out" "$src/scripts/sweep.sbatch" "$spec" "$out" 4 > /dev/null ||
  fail "sbatch --array=3 did not submit"
for _ in $(seq 1 600); do
  [ -f "$work/again-3.out" ] && [ -z "$(squeue -h 2> /dev/null)" ] && break
  sleep 0.5
done
n=$(ls "$out/runs" | grep -c '\.json$' || true)
[ "$n" = 10 ] || fail "task 3 run again alone wrote $n run files, expected the 10 of shard 3/4: $(cat "$work/again-3.out")"
echo "Slurm: a 4-task job array and its merge job gave the unsharded results; a task resubmitted alone ran its own shard"
