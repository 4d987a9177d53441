# shellcheck shell=bash
# A one-node Slurm cluster on 127.0.0.1 for tests (sourced, not run): munged with its own key and
# socket, slurmctld and slurmd with a private slurm.conf, every file under one folder. No systemd,
# no cgroups (proctrack/linuxproc, task/none), so it runs as root in a plain Debian root.
#   slurm_cluster_start DIR   starts the three daemons, exports SLURM_CONF, waits for the node
#   slurm_cluster_stop        ends the daemons it started, by their pids (safe to call twice)
# Debian's packages: munge, slurmctld, slurmd, slurm-client (.ci/install-deps --slurm).
slurm_cluster_pids=()
slurm_cluster_conf=""  # this cluster's slurm.conf, so that stop never talks to another cluster

slurm_cluster_free_ports() {  # two TCP ports free on 127.0.0.1 now
  python3 -c 'import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])'
}

slurm_cluster_stop() {
  local pid
  # Jobs still running (a check that failed half-way) end first, so no slurmstepd outlives slurmd.
  if [ -n "$slurm_cluster_conf" ] && [ -n "$(SLURM_CONF=$slurm_cluster_conf squeue -h -o %i 2>/dev/null)" ]; then
    SLURM_CONF=$slurm_cluster_conf scancel --full --quiet --user="$(id -un)" 2>/dev/null
    for _ in $(seq 50); do
      [ -z "$(SLURM_CONF=$slurm_cluster_conf squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.1
    done
  fi
  for pid in "${slurm_cluster_pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${slurm_cluster_pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  slurm_cluster_pids=()
  slurm_cluster_conf=""
}

slurm_cluster_start() {
  local dir=$1 ctld_port slurmd_port
  mkdir -p "$dir/state" "$dir/spool" "$dir/log" "$dir/munge"
  chmod 700 "$dir" "$dir/munge"
  # munge: a key of its own, its socket in this folder, so no system munged is needed or touched
  head -c 1024 /dev/urandom > "$dir/munge/munge.key"
  chmod 400 "$dir/munge/munge.key"
  munged --foreground --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/socket" \
    --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/seed" --log-file="$dir/log/munged.log" \
    2>>"$dir/log/munged.log" &
  slurm_cluster_pids+=($!)
  for _ in $(seq 50); do [ -S "$dir/munge/socket" ] && break; sleep 0.1; done
  [ -S "$dir/munge/socket" ] || { echo "munged did not start: $(tail -1 "$dir/log/munged.log")"; return 1; }

  read -r ctld_port slurmd_port < <(slurm_cluster_free_ports)
  cat > "$dir/slurm.conf" <<EOF
ClusterName=ltmctest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  # slurmd loads a cgroup plugin even with linuxproc and task/none; left to find one itself, it
  # fails where /sys/fs/cgroup is not mounted (a chroot). The v1 plugin is loaded and never used.
  echo "CgroupPlugin=cgroup/v1" > "$dir/cgroup.conf"
  slurm_cluster_conf=$dir/slurm.conf
  export SLURM_CONF=$slurm_cluster_conf
  slurmctld -D -i -f "$SLURM_CONF" >>"$dir/log/slurmctld.out" 2>&1 &
  slurm_cluster_pids+=($!)
  slurmd -D -N localhost -f "$SLURM_CONF" >>"$dir/log/slurmd.out" 2>&1 &
  slurm_cluster_pids+=($!)
  local state=""
  for _ in $(seq 300); do
    state=$(sinfo -h -n localhost -o %T 2>/dev/null)
    [ "$state" = idle ] && return 0
    sleep 0.1
  done
  echo "the Slurm node is not idle after 30 s (state '${state:-none}'); slurmctld: $(tail -1 "$dir/log/slurmctld.log" 2>/dev/null); slurmd: $(tail -1 "$dir/log/slurmd.log" 2>/dev/null)"
  return 1
}
