#!/usr/bin/env bash
# tests/sweep_slurm_test.sh LT3B SOURCE_DIR (ctest: sweep_slurm_test, label slurm)
#
# A real Slurm: brings up munged, slurmctld and slurmd on localhost in a temporary directory, as
# root and without systemd, submits a small plan's job array with scripts/slurm/submit, cancels
# one running element, waits for the array and its collect job, submits the plan again, and
# checks that every task is complete exactly once (done or failed, ran to its end once, never
# partial), that the cancelled one was run again, and that sweep.csv lists all of them. The
# cluster is torn down on every exit, failure included (trap). Needs the packages slurmctld,
# slurmd, slurm-client and munge, which scripts/bootstrap installs: without them it fails rather
# than skip, so that a missing cluster cannot pass for a passing test.
set -euo pipefail
lt3b=$(realpath "$1")
src=$(realpath "$2")
start_s=$(date +%s.%N)
elapsed() { awk -v a="$start_s" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }
fail() {
  echo "sweep_slurm_test: FAIL: $*" >&2
  exit 1
}
[[ $(id -u) -eq 0 ]] || fail "must run as root (the daemons run without systemd, as root)"
for program in munged slurmctld slurmd sbatch squeue scancel sinfo; do
  command -v "$program" > /dev/null ||
    fail "$program not found: scripts/bootstrap installs slurmctld slurmd slurm-client munge"
done

tmp=$(mktemp -d /tmp/lt3b_slurm_test.XXXXXX)
chmod 755 "$tmp"
stop_daemons() {
  local pidfile pid
  for pidfile in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munge/munged.pid"; do
    [[ -s $pidfile ]] || continue
    pid=$(cat "$pidfile")
    kill "$pid" 2> /dev/null || continue
    for _ in $(seq 50); do
      kill -0 "$pid" 2> /dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2> /dev/null || true
  done
}
teardown() {
  local rc=$?
  # Jobs first, so that no element is left running under a dead slurmd.
  [[ -n ${SLURM_CONF:-} ]] && scancel --full --quiet --user=root 2> /dev/null || true
  stop_daemons
  if [[ $rc -ne 0 ]]; then
    echo "--- slurmctld.log (tail)" >&2
    tail -n 20 "$tmp/slurmctld.log" >&2 2> /dev/null || true
    echo "--- slurmd.log (tail)" >&2
    tail -n 20 "$tmp/slurmd.log" >&2 2> /dev/null || true
  fi
  if [[ -z ${LT3B_KEEP_SLURM_TEST:-} ]]; then rm -rf "$tmp"; else echo "kept $tmp" >&2; fi
  exit $rc
}
trap teardown EXIT
trap 'exit 130' INT TERM

# munge: its own key (mode 400), socket directory (755), pid, log and seed files.
mkdir -p "$tmp/munge" "$tmp/spool" "$tmp/state"
chmod 755 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket.2
munged --force --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
  --seed-file="$tmp/munge/munged.seed"

# Ports of our own, so that a second run (or another cluster) on this machine does not collide.
port=$((20000 + ($$ % 5000) * 2))
memory=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
host=$(hostname -s)
cat > "$tmp/slurm.conf" << CONF
ClusterName=lt3btest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
KillWait=5
MinJobAge=300
NodeName=lt3btest NodeHostname=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=$((memory / 2)) State=UNKNOWN
PartitionName=test Nodes=lt3btest Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N lt3btest
for i in $(seq 300); do
  state=$(sinfo -h -n lt3btest -o %T 2> /dev/null || true)
  [[ $state == idle ]] && break
  [[ $i -eq 300 ]] && fail "the node is not idle after 30 s (state '$state')"
  sleep 0.1
done
echo "cluster up in $(elapsed) s"

# The plan: four verify tasks of 5-8 s each (a short swarm, tests/data/sweep_small.toml).
cat > "$tmp/plan.toml" << PLAN
command = "verify"
case = "$src/tests/data/sweep_small.toml"
[axes]
seed = [1, 2, 3, 4]
[options]
no_plots = true
no_polish = true
max_iterations = 30
PLAN
out=$tmp/out
wait_for_jobs() {  # until no job of ours is pending or running
  for _ in $(seq 1800); do
    [[ -z $(squeue -h -o %i) ]] && return 0
    sleep 0.2
  done
  fail "jobs still queued after 6 minutes: $(squeue)"
}

ids=$(LT3B=$lt3b "$src/scripts/slurm/submit" "$tmp/plan.toml" "$out" 2)
echo "submitted: $ids"
array=$(echo "$ids" | awk '{print $2}')
# One running element, cancelled mid-task.
cancelled=
for _ in $(seq 600); do
  cancelled=$(squeue -h -r -j "$array" -t RUNNING -o %K | head -n 1)
  [[ -n $cancelled ]] && break
  sleep 0.1
done
[[ -n $cancelled ]] || fail "no element of array $array ran within 60 s"
sleep 1  # inside its command, past the runner's start
scancel "${array}_${cancelled}"
echo "cancelled element $cancelled"
wait_for_jobs
[[ ! -e $out/tasks/$cancelled ]] || fail "the cancelled task $cancelled has a result: $(cat "$out/tasks/$cancelled/status")"
[[ -f $out/sweep.csv ]] || fail "the collect job wrote no sweep.csv"
grep -q "^$cancelled,.*,missing," "$out/sweep.csv" || fail "sweep.csv does not list task $cancelled as missing"

LT3B=$lt3b "$src/scripts/slurm/submit" "$tmp/plan.toml" "$out" 2
wait_for_jobs

# Every task complete, whole, and run to its end exactly once; the cancelled one started twice.
for id in 0 1 2 3; do
  status=$(cat "$out/tasks/$id/status" 2> /dev/null) || fail "task $id has no status"
  [[ $status == done || $status == failed:* ]] || fail "task $id: status '$status'"
  for file in log task.json report.json; do
    [[ -s $out/tasks/$id/$file ]] || fail "task $id has no $file"
  done
  ends=$(cat "$out"/slurm/task-*.out | grep -cE "^sweep: task $id \(.*\) (done in|failed)" || true)
  [[ $ends -eq 1 ]] || fail "task $id ran to its end $ends times"
  starts=$(cat "$out"/slurm/task-*.out | grep -c "^sweep: task $id (.*) started" || true)
  expected=1
  [[ $id == "$cancelled" ]] && expected=2
  [[ $starts -eq $expected ]] || fail "task $id started $starts times, expected $expected"
done
leftovers=$(find "$out/tasks" -mindepth 1 -maxdepth 1 -name '.*' | wc -l)
[[ $leftovers -eq 0 ]] || fail "$leftovers temporary directories left in $out/tasks"
[[ $(grep -c "" "$out/sweep.csv") -eq 5 ]] || fail "sweep.csv has not 4 rows: $(cat "$out/sweep.csv")"
grep -q ",missing," "$out/sweep.csv" && fail "sweep.csv still lists a missing task"
echo "sweep_slurm_test: passed in $(elapsed) s"
