#!/usr/bin/env bash
# A campaign on a real Slurm: a single-node cluster started here (munged, slurmctld, slurmd,
# every file under the state folder, stopped by their process ids), the campaign submitted as
# a job array with campaign/slurm/campaign.sbatch, merged, and the merged table proved equal,
# byte for byte, to the one a single process writes. Where Slurm cannot start, the test fails
# with the reason (no silent skip).
#   slurm_campaign_test.sh SLIMO SOURCE_DIR STATE_DIR
set -euo pipefail
slimo=$1 source=$2 state=$3
fail() { echo "slurm_campaign_test: FAILED: $*" >&2; exit 1; }
for tool in munged mungekey slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null || fail "$tool is not installed (toolchain/setup.sh installs slurm-wlm and munge)"
done

# slurmd's step sockets (SPOOL/localhost_JOB.STEP) and munged's must fit a Unix socket path
# (108 bytes): a build folder deeper than that keeps its state in a short folder of /tmp.
if [ ${#state} -gt 64 ]; then
  state=$(mktemp -d /tmp/slimo-slurm.XXXXXX)
fi
rm -rf "$state"
mkdir -p "$state"/{munge,log,run,ctld,spool,out}
chmod 755 "$state" "$state/munge"  # munged checks the socket folder's permissions
pids=()
stop() {
  # A job's slurmstepd outlives slurmd (its own session): cancel the jobs first.
  if [ ${#pids[@]} -gt 0 ]; then
    scancel --full --user=root 2>/dev/null || true
    for _ in $(seq 1 50); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.1; done
  fi
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  [ -f "$state/munge/munged.pid" ] && kill -TERM "$(cat "$state/munge/munged.pid")" 2>/dev/null || true
}
trap stop EXIT

# Ports of our own, away from a real Slurm's 6817/6818, moved by the process id so that two
# suites on one machine do not meet.
port=$((20000 + ($$ % 20000) * 2))
cat >"$state/slurm.conf" <<CONF
ClusterName=slimo-test
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$state/munge/munge.socket
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/run/slurmctld.pid
SlurmdPidFile=$state/run/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=campaign Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$state/slurm.conf

mungekey -c -k "$state/munge/munge.key" || fail "mungekey could not make a key"
munged --force --key-file="$state/munge/munge.key" --socket="$state/munge/munge.socket" \
  --pid-file="$state/munge/munged.pid" --log-file="$state/log/munged.log" \
  --seed-file="$state/munge/munged.seed" || fail "munged did not start: $(cat "$state/log/munged.log" 2>/dev/null)"
slurmctld -D -f "$SLURM_CONF" >"$state/log/slurmctld.out" 2>&1 </dev/null &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N localhost >"$state/log/slurmd.out" 2>&1 </dev/null &
pids+=($!)
node=
for _ in $(seq 1 300); do
  node=$(sinfo -h -N -n localhost -o '%t' 2>/dev/null || true)
  [ "$node" = idle ] && break
  sleep 0.2
done
[ "$node" = idle ] || fail "the node is '$node', not idle, after 60 s: $(tail -5 "$state/log/slurmctld.log" "$state/log/slurmd.log" 2>&1)"

# The campaign: 40 runs of the bench on drawn inertias and load torques, in 4 array tasks.
export SLIMO=$slimo OUT=$state/out
export CAMPAIGN="--draw T_m=normal:0.278:0.03 --draw torque=uniform:0:0.2 --samples 40 --seed 5"
# shellcheck disable=SC2086
"$slimo" campaign $CAMPAIGN --out "$state/one-process.csv" >/dev/null
sbatch --wait --array=1-4 --chdir="$state/log" "$source/campaign/slurm/campaign.sbatch" \
  >"$state/log/sbatch.out" 2>&1 || fail "the job array failed: $(cat "$state/log/sbatch.out" "$state"/log/slimo-campaign-*.log 2>&1)"
shards=("$OUT"/shard-*.csv)
[ "${#shards[@]}" -eq 4 ] || fail "${#shards[@]} shards written, not 4: ${shards[*]}"
"$slimo" campaign --merge "${shards[@]}" --out "$state/merged.csv" >/dev/null ||
  fail "the merge refused the shards"
cmp "$state/one-process.csv" "$state/merged.csv" ||
  fail "the merged table differs from the single process' one"
echo "slurm_campaign_test: 4 array tasks on Slurm $(sinfo -V | cut -d' ' -f2), merged table equal to the single process' ($(($(wc -l <"$state/merged.csv") - 1)) runs)"
