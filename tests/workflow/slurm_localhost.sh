#!/usr/bin/env bash
# A private single-node SLURM cluster on localhost, for tests/workflow/test_slurm.py and by hand.
#
#   tests/workflow/slurm_localhost.sh start DIR   # DIR: new or empty; mode 0755 is set on it
#   export SLURM_CONF=DIR/slurm.conf PATH=DIR/bin:$PATH   # sbatch/squeue/snakemake use it
#   tests/workflow/slurm_localhost.sh stop DIR    # cancels its jobs, stops the daemons by PID
#
# Everything lives in DIR: its own munge key and socket (AuthInfo=socket=...), slurm.conf,
# state, spool, PID and log files. Nothing under /etc, /run or /var is written, so a system
# munged or SLURM is left alone (set SLURMCTLD_PORT / SLURMD_PORT when 6817/6818 are taken).
# No accounting (no slurmdbd): `sacct` has nothing to report, so clients must poll `squeue`
# (snakemake: --slurm-status-command squeue).
# DIR/bin/srun wraps the real srun and sets SLURM_CONF again: the job step executor
# (snakemake-executor-plugin-slurm-jobstep 0.6) removes every SLURM_* variable except the
# job's identity before it calls srun inside the job, so the inner srun would look for
# /etc/slurm/slurm.conf. A real cluster keeps its configuration there (or runs configless); a
# private one in DIR cannot. Facts behind the configuration:
# shared/notes/slurm-single-node.md (Debian 12, slurm-wlm 22.05, munge 0.5).
#
# Exit status of `start`: 0 the cluster is up (node idle); 77 SLURM cannot run here (the reason
# is the last line on stderr: not root, a command missing); anything else: it should have
# started and did not (the daemons' logs are printed).
set -euo pipefail

CANNOT=77
die_cannot() { echo "slurm_localhost: cannot run SLURM here: $*" >&2; exit "$CANNOT"; }
die() { echo "slurm_localhost: $*" >&2; exit 1; }

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1
dir=$2

stop_pidfile() {  # stop_pidfile NAME FILE: SIGTERM, wait up to 10 s, then SIGKILL
    local name=$1 file=$2 pid
    [ -s "$file" ] || return 0
    pid=$(cat "$file")
    if kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid" 2>/dev/null || true
        for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        if kill -0 "$pid" 2>/dev/null; then
            echo "slurm_localhost: $name (pid $pid) ignored SIGTERM; SIGKILL" >&2
            kill -KILL "$pid" 2>/dev/null || true
        fi
    fi
    rm -f "$file"
}

show_logs() {
    for f in "$dir"/log/*.log; do
        [ -f "$f" ] || continue
        echo "----- $f (last 30 lines)" >&2
        tail -n 30 "$f" >&2
    done
}

if [ "$action" = stop ]; then
    [ -d "$dir" ] || exit 0
    if [ -f "$dir/slurm.conf" ] && [ -s "$dir/pid/slurmctld.pid" ]; then
        # cancel the jobs left on this private cluster (SLURM_CONF points at DIR), anyone's
        left=$(SLURM_CONF="$dir/slurm.conf" squeue -h -o %i 2>/dev/null || true)
        if [ -n "$left" ]; then
            # shellcheck disable=SC2086
            SLURM_CONF="$dir/slurm.conf" scancel $left 2>/dev/null || true
            sleep 2
        fi
    fi
    stop_pidfile slurmd "$dir/pid/slurmd.pid"
    stop_pidfile slurmctld "$dir/pid/slurmctld.pid"
    stop_pidfile munged "$dir/pid/munged.pid"
    exit 0
fi
[ "$action" = start ] || usage

# --- can SLURM run here?
[ "$(id -u)" -eq 0 ] || die_cannot "not root (uid $(id -u)): slurmd must run as root to launch jobs (tests/workflow/test_slurm.py also tries password-less sudo)"
for cmd in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol scancel srun; do
    command -v "$cmd" >/dev/null 2>&1 \
        || PATH="$PATH:/usr/sbin:/sbin" command -v "$cmd" >/dev/null 2>&1 \
        || die_cannot "'$cmd' not found (Debian: apt-get install slurm-wlm munge)"
done
export PATH="$PATH:/usr/sbin:/sbin"

mkdir -p "$dir"
[ -z "$(ls -A "$dir")" ] || die "$dir is not empty"
dir=$(cd "$dir" && pwd)
# munged wants every directory above its socket searchable by all
chmod 0755 "$dir"
mkdir -p "$dir"/{munge,state,spool,pid,log,bin}
chmod 0755 "$dir/munge"

host=$(hostname -s)
cpus=$(nproc)
# RealMemory a little under the machine's (a node reporting less than configured is drained)
mem_mb=$(awk '/^MemTotal:/ {printf "%d", $2 / 1024 * 0.9}' /proc/meminfo)
ctld_port=${SLURMCTLD_PORT:-6817}
slurmd_port=${SLURMD_PORT:-6818}
user=$(id -un)

mungekey --create --keyfile="$dir/munge/munge.key"
cat > "$dir/slurm.conf" <<EOF
# written by tests/workflow/slurm_localhost.sh: a private one-node cluster on $host
ClusterName=sphflume-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SlurmdParameters=config_overrides
ReturnToService=2
MinJobAge=300
MailProg=/bin/true
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/pid/slurmctld.pid
SlurmdPidFile=$dir/pid/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
NodeName=$host NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"
real_srun=$(command -v srun)
cat > "$dir/bin/srun" <<EOF
#!/bin/sh
# srun with this cluster's SLURM_CONF (written by tests/workflow/slurm_localhost.sh, see there)
SLURM_CONF=\${SLURM_CONF:-$SLURM_CONF} exec $real_srun "\$@"
EOF
chmod 0755 "$dir/bin/srun"

started_ok=0
trap '[ "$started_ok" -eq 1 ] || { show_logs; bash "$0" stop "$dir"; }' EXIT

munged --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/pid/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed" \
    || die "munged did not start"
slurmctld -f "$SLURM_CONF" || die "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N "$host" || die "slurmd did not start"

# wait (up to 30 s) for the node to be idle; each query at most 3 s, daemons must stay up.
# A daemon writes its PID file after it forks: on a loaded machine that can take seconds
# (seen at load 4 on 2 cores: slurmd's file not there at the first look), so a missing file
# is only an error after 10 s; a PID file whose process is gone is one at once.
state=""
deadline=$((SECONDS + 30))
pid_deadline=$((SECONDS + 10))
while [ "$SECONDS" -lt "$deadline" ]; do
    for name in munged slurmctld slurmd; do
        pid=$(cat "$dir/pid/$name.pid" 2>/dev/null || true)
        if [ -z "$pid" ]; then
            [ "$SECONDS" -lt "$pid_deadline" ] || die "$name wrote no PID file in 10 s"
        else
            kill -0 "$pid" 2>/dev/null || die "$name exited (PID $pid)"
        fi
    done
    state=$(timeout 3 sinfo -h -N -n "$host" -o '%T' 2>/dev/null || true)
    [ "$state" = idle ] && break
    sleep 0.5
done
[ "$state" = idle ] || die "node $host is '${state:-unreachable}' after 30 s, not idle"
started_ok=1
echo "slurm_localhost: up in $dir (node $host, $cpus CPUs, $mem_mb MB, ports $ctld_port/$slurmd_port); export SLURM_CONF=$SLURM_CONF PATH=$dir/bin:\$PATH"
