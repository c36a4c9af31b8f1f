#!/bin/sh
# scripts/sweep --slurm through a real, throw-away single-node Slurm: munged,
# slurmctld and slurmd started on localhost from a minimal slurm.conf in a
# temporary folder (own ports and sockets, no systemd, no cgroups:
# proctrack/linuxproc, task/none), then a 2x2 sweep submitted as a job array
# with a collection job after it.  Checks the 4 rows of summary.csv written by
# that collection job (variants v001..v004, the heat map of the
# --plot-quantity given at submission), and that a resubmission finds nothing
# left to run.
# Skips (exit 77) when not root or when slurmctld, slurmd, sbatch or munged
# are not installed (Debian: slurmctld slurmd slurm-client munge).
set -eu
. tests/regress/lib.sh
skip() { echo "SKIP: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root (slurmd runs the jobs as root here)"
for p in slurmctld slurmd sbatch squeue munged munge; do
  command -v "$p" > /dev/null 2>&1 || skip "$p not installed (apt-get install slurmctld slurmd slurm-client munge)"
done
command -v parallel > /dev/null 2>&1 || fail "GNU parallel not installed (scripts/deps.sh installs it)"
d=$(mktemp -d); chmod 755 "$d"
pids=""
cleanup() {
  for p in $pids; do kill "$p" 2> /dev/null || true; done
  for p in $pids; do wait "$p" 2> /dev/null || true; done
  rm -rf "$d"
}
trap cleanup EXIT INT TERM
logs() { for f in "$d"/munge/munged.log "$d"/slurmctld.log "$d"/slurmd.log; do echo "== $f"; tail -n 15 "$f" 2> /dev/null || true; done; }
# munge, with its own key and socket
mkdir -p "$d/munge" "$d/state" "$d/spool"
dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 2> /dev/null; chmod 600 "$d/munge/munge.key"
munged -F -f --socket="$d/munge/sock" --key-file="$d/munge/munge.key" --log-file="$d/munge/munged.log" \
  --pid-file="$d/munge/munged.pid" --seed-file="$d/munge/seed" > "$d/munge/munged.out" 2>&1 &
pids="$pids $!"
i=0; until munge -S "$d/munge/sock" -n > /dev/null 2>&1; do i=$((i + 1)); [ $i -lt 50 ] || { logs; fail "munged did not start"; }; sleep 0.1; done
# ports from the process id, away from a real Slurm's 6817/6818
port=$((20000 + $$ % 20000 * 2))
host=$(hostname -s)
cat > "$d/slurm.conf" << CONF
ClusterName=boomdyntest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$d/munge/sock
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
SchedulerType=sched/builtin
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$d/slurm.conf"
slurmctld -D -i > "$d/slurmctld.out" 2>&1 &
pids="$pids $!"
slurmd -D > "$d/slurmd.out" 2>&1 &
pids="$pids $!"
i=0; until sinfo -h -o %T 2> /dev/null | grep -q idle; do
  i=$((i + 1)); [ $i -lt 100 ] || { logs; fail "the Slurm node did not come up"; }; sleep 0.2
done
echo "slurm up: $(sinfo -h -o '%P %D %T %N')"
o=$d/sw
sweep() { BD_BIN="$BD" bash scripts/sweep cases/wisp_extrusion.yaml deployment.v_max=0.2,0.4 beam.segment_length=2.5,5 \
  --set deployment.final_length=40 --set 'run.probes=[20]' --plot-quantity max_axial_force -o "$o" --slurm -j 2; }
sweep | tee "$d/log1"
grep -q 'submitted job array' "$d/log1" || fail "no job array submitted"
i=0; until [ -z "$(squeue -h 2> /dev/null)" ] && [ -f "$o/summary.csv" ]; do
  i=$((i + 1)); [ $i -lt 300 ] || { squeue; logs; fail "the jobs did not finish in 60 s"; }; sleep 0.2
done
cat "$o"/slurm/*.out
[ "$(ls "$o"/slurm/ | grep -c '^[0-9]*_[0-9]*\.out$')" -eq 4 ] || fail "expected 4 array task logs in $o/slurm"
[ -n "$(ls "$o"/slurm/collect_*.out 2> /dev/null)" ] || fail "no log of the collection job"
rows=$(awk 'END { print NR - 1 }' "$o/summary.csv")
[ "$rows" -eq 4 ] || fail "summary.csv has $rows rows, expected 4"
[ "$(awk -F, 'NR > 1 && $4 == "completed"' "$o/summary.csv" | wc -l)" -eq 4 ] || fail "not all 4 variants completed"
# the short names, and the plot quantity the collection job found in sweep.conf
[ "$(awk -F, 'NR > 1 { printf "%s ", $1 }' "$o/summary.csv")" = "v001 v002 v003 v004 " ] || fail "summary.csv variants: $(cut -d, -f1 "$o/summary.csv")"
[ "$(wc -l < "$o/variants.csv")" -eq 5 ] || fail "variants.csv: $(cat "$o/variants.csv")"
grep -qx '# q1: max_axial_force: max axial force (N)' "$o/sweep.dat" || fail "the collection job's sweep.dat: $(sed -n 4p "$o/sweep.dat")"
# everything done: a resubmission runs nothing
sweep | tee "$d/log2"
grep -q 'nothing to run' "$d/log2" || fail "the resubmission should find nothing to run"
