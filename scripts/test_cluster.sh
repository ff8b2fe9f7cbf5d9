#!/usr/bin/env bash
# make test-cluster: starts a one-node Slurm cluster on this machine (munged,
# slurmctld, slurmd with a slurm.conf and munge key of their own in a
# temporary directory, no system service touched), runs studies/small.yaml
# through it with Snakemake's generic cluster submission (every job an
# sbatch job), checks the report like tests/cli/test_study.sh does, and
# stops the daemons by their pids. Where a cluster cannot be started it
# says why and fails.
#   scripts/test_cluster.sh [PATH_TO_GRANFLOW]   (default build/granflow)
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
GRANFLOW=$(realpath "${1:-$ROOT/build/granflow}")
die() { echo "test_cluster: FAIL: $*" >&2; exit 1; }

[ -x "$GRANFLOW" ] || die "granflow binary '$GRANFLOW' not found (build it first: make build)"
for tool in munged slurmctld slurmd sbatch sinfo snakemake; do
  command -v "$tool" >/dev/null || PATH=$PATH:/usr/sbin command -v "$tool" >/dev/null ||
    die "'$tool' is not installed (apt-get install --no-install-recommends slurmctld slurmd slurm-client munge snakemake)"
done
export PATH=$PATH:/usr/sbin
[ "$(id -u)" -eq 0 ] || die "the one-node cluster runs its daemons as root here; run as root (id -u is $(id -u))"
export USER=${USER:-$(id -un)}

TMP=$(mktemp -d /tmp/granflow_cluster.XXXXXX)
chmod 755 "$TMP"
PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
  done
  if [ "${KEEP_CLUSTER_TMP:-0}" = 1 ]; then echo "kept $TMP"; else rm -rf "$TMP"; fi
}
trap cleanup EXIT
show_logs() { for f in "$TMP"/*.log; do echo "--- $f"; tail -n 15 "$f"; done; }

# ---- munge ---------------------------------------------------------------------------
mkdir -p "$TMP/munge" && chmod 700 "$TMP/munge"
dd if=/dev/urandom of="$TMP/munge/munge.key" bs=1024 count=1 status=none && chmod 400 "$TMP/munge/munge.key"
SOCKET=$TMP/munge/munge.socket
munged -F --force --key-file="$TMP/munge/munge.key" --socket="$SOCKET" --pid-file="$TMP/munge/munged.pid" \
  --seed-file="$TMP/munge/munged.seed" --log-file="$TMP/munged.log" >>"$TMP/munged.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [ -S "$SOCKET" ] && break; sleep 0.1; done
[ -S "$SOCKET" ] || { show_logs; die "munged did not start (its log is above)"; }

# ---- slurm.conf of its own -------------------------------------------------------------
HOST=$(hostname -s)
CPUS=$(nproc)
PORT=$((20000 + $$ % 20000))
mkdir -p "$TMP/state" "$TMP/spool" "$TMP/jobs"
export SLURM_CONF=$TMP/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=granflowtest
SlurmctldHost=$HOST
SlurmUser=root
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
AuthType=auth/munge
AuthInfo=socket=$SOCKET
CredType=cred/munge
StateSaveLocation=$TMP/state
SlurmdSpoolDir=$TMP/spool
SlurmctldPidFile=$TMP/slurmctld.pid
SlurmdPidFile=$TMP/slurmd.pid
SlurmctldLogFile=$TMP/slurmctld.log
SlurmdLogFile=$TMP/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
SchedulerType=sched/backfill
NodeName=$HOST CPUs=$CPUS State=UNKNOWN
PartitionName=granflow Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld -D -i -f "$SLURM_CONF" >>"$TMP/slurmctld.log" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" >>"$TMP/slurmd.log" 2>&1 &
PIDS+=($!)
state=""
for _ in $(seq 60); do
  state=$(sinfo -h -n "$HOST" -o %T 2>/dev/null | head -n1)
  [ "$state" = idle ] && break
  sleep 1
done
[ "$state" = idle ] || { show_logs; die "the one-node cluster did not come up (node state '${state:-none}'; logs above)"; }
echo "test_cluster: one-node Slurm up on $HOST ($CPUS CPUs, port $PORT)"

# ---- the small study through sbatch ------------------------------------------------------
WORK=$TMP/study
mkdir -p "$WORK" && cd "$WORK" || exit 1
export PATH=$(dirname "$GRANFLOW"):$PATH
t0=$(date +%s)
snakemake -s "$ROOT/workflow/Snakefile" --configfile "$ROOT/studies/small.yaml" --jobs "$CPUS" --latency-wait 30 \
  --cluster "sbatch --parsable --cpus-per-task={threads} --output=$TMP/jobs/slurm-%j.out" >snakemake.log 2>&1
rc=$?
echo "test_cluster: snakemake through sbatch exited $rc after $(($(date +%s) - t0)) s"
if [ "$rc" -ne 0 ]; then
  grep -A10 'Error' snakemake.log | head -30
  show_logs
  die "the small study failed on the cluster"
fi
submitted=$(grep -c 'Submitted job .* with external jobid' snakemake.log)
outs=$(ls "$TMP"/jobs/slurm-*.out 2>/dev/null | wc -l)
# 24 runs + 12 analyses + 2 fssa + 1 report (rule `all` runs locally).
[ "$submitted" -eq 39 ] || die "$submitted jobs were submitted through sbatch (expected the 39 jobs of the study)"
[ "$outs" -eq "$submitted" ] || die "$submitted jobs submitted but $outs Slurm job outputs written"
/usr/bin/python3 "$ROOT/tests/cli/check_report.py" results/small/report \
  --figures pdf_du,correlation,spectrum,ccdf_raw,clusters,psi,flow_rate,flow_phi,md_aqs_stress ||
  die "the report of the cluster run is not complete"
echo "test_cluster: PASS ($submitted sbatch jobs, report at results/small/report/index.html)"
