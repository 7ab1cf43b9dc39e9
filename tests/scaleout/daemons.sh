#!/usr/bin/env bash
# Sourced by tests/scaleout/run: the packages, a scratch folder ($scratch) and the daemons of the
# scale-out tests, all on this machine: munged, a one-node Slurm (slurmctld, slurmd) and an sshd on
# 127.0.0.1, with SLURM_CONF and PARALLEL_SSH set for them. Every daemon is stopped by its pid, and
# the scratch folder removed, when the shell that sourced this exits, whatever the reason.

# ---------------------------------------------------------------------------------------------
# Packages. Debian's packages of daemons start them when installed, unless policy-rc.d says no:
# this script says no while it installs, so that only the daemons below, its own, ever run.
packages=(slurm-wlm munge parallel openssh-server openssh-client rsync)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing Debian packages: ${missing[*]}"
  policy=/usr/sbin/policy-rc.d own_policy=
  if [ ! -e $policy ]; then printf '#!/bin/sh\nexit 101\n' > $policy && chmod +x $policy && own_policy=1; fi
  apt_log=$(mktemp)
  apt-get update -qq > "$apt_log" 2>&1 &&
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >> "$apt_log" 2>&1
  status=$?
  if [ -n "$own_policy" ]; then rm -f $policy; fi
  if [ $status -ne 0 ]; then cat "$apt_log"; fi
  rm -f "$apt_log"
  [ $status -eq 0 ] || { echo "tests/scaleout/run: apt-get install failed"; exit 2; }
fi

# ---------------------------------------------------------------------------------------------
# The scratch folder and the daemons, stopped by their pids on any exit.
scratch=$(mktemp -d /tmp/micarl-scaleout.XXXXXX)
chmod 755 "$scratch"
pids=() own_run_sshd=
stop_daemons() {
  [ "$BASHPID" = "$$" ] || return 0  # not in a subshell that inherited the trap
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$scratch/slurm/slurmctld.pid" ]; then
    scancel --user="$(id -un)" 2>/dev/null
    for _ in $(seq 20); do squeue -h 2>/dev/null | grep -q . || break; sleep 0.5; done
  fi
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then kill -KILL "$pid"; fi
  done
  if [ -n "$own_run_sshd" ]; then rmdir /run/sshd 2>/dev/null; fi
  rm -rf "$scratch"
}
trap stop_daemons EXIT
trap 'exit 130' INT TERM
die() { echo "tests/scaleout/run: $*"; exit 2; }

# A TCP port on 127.0.0.1 that nothing listens on.
free_port() {
  local port
  while true; do
    port=$((30000 + RANDOM % 30000))
    (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null || { echo $port; return; }
  done
}
# Waits up to $1 seconds for the command that follows to succeed.
wait_for() {
  local seconds=$1
  shift
  for _ in $(seq $((seconds * 10))); do "$@" && return 0; sleep 0.1; done
  return 1
}
# The pid in file $1 (written by a daemon as it starts), added to those to stop.
track_pid() {
  wait_for 10 test -s "$1" || die "no pid file $1"
  pids=("$(cat "$1")" "${pids[@]}")
}

# munge, as its own user, with its own key and socket in the scratch folder.
mkdir -p "$scratch/munge/private"
chown munge:munge "$scratch/munge" "$scratch/munge/private"
chmod 700 "$scratch/munge/private"
runuser -u munge -- mungekey -c -k "$scratch/munge/private/munge.key" || die "mungekey failed"
runuser -u munge -- munged --key-file="$scratch/munge/private/munge.key" --socket="$scratch/munge/socket" \
  --pid-file="$scratch/munge/munged.pid" --log-file="$scratch/munge/private/munged.log" \
  --seed-file="$scratch/munge/private/munged.seed" || die "munged did not start"
track_pid "$scratch/munge/munged.pid"

# Slurm: one node, this machine's cores, no cgroup plugin (they would write at the top of the
# machine's cgroup hierarchies), no accounting, everything in the scratch folder.
mkdir -p "$scratch/slurm/state" "$scratch/slurm/spool"
export SLURM_CONF=$scratch/slurm/slurm.conf
cat > "$SLURM_CONF" <<EOF
ClusterName=micarl-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$scratch/munge/socket
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MailProg=/bin/true
KillWait=5
ReturnToService=2
StateSaveLocation=$scratch/slurm/state
SlurmdSpoolDir=$scratch/slurm/spool
SlurmctldPidFile=$scratch/slurm/slurmctld.pid
SlurmdPidFile=$scratch/slurm/slurmd.pid
SlurmctldLogFile=$scratch/slurm/slurmctld.log
SlurmdLogFile=$scratch/slurm/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$(awk '/MemTotal/ { print int($2 / 2048) }' /proc/meminfo) State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld || die "slurmctld did not start (see $scratch/slurm/slurmctld.log)"
track_pid "$scratch/slurm/slurmctld.pid"
slurmd -N localhost || die "slurmd did not start"
track_pid "$scratch/slurm/slurmd.pid"
node_idle() { [ "$(sinfo -h -n localhost -o %T 2>/dev/null)" = idle ]; }
wait_for 30 node_idle || die "the Slurm node did not come up: $(sinfo 2>&1)"

# sshd on 127.0.0.1 alone, with a key made here: GNU parallel's ssh logins to "micarl-test". (Not
# through one shared master connection: a job's remote processes end with its own connection.)
mkdir -p "$scratch/ssh"
chmod 700 "$scratch/ssh"
ssh-keygen -q -t ed25519 -N '' -f "$scratch/ssh/host_key" && ssh-keygen -q -t ed25519 -N '' -f "$scratch/ssh/key" ||
  die "ssh-keygen failed"
cp "$scratch/ssh/key.pub" "$scratch/ssh/authorized_keys"
ssh_port=$(free_port)
cat > "$scratch/ssh/sshd_config" <<EOF
ListenAddress 127.0.0.1
Port $ssh_port
HostKey $scratch/ssh/host_key
PidFile $scratch/ssh/sshd.pid
AuthorizedKeysFile $scratch/ssh/authorized_keys
PasswordAuthentication no
KbdInteractiveAuthentication no
PermitRootLogin prohibit-password
UsePAM no
StrictModes no
# Debian's bash reads ~/.bashrc in a shell started by sshd unless SHLVL says it is nested: without
# this, root's profile here (pyenv's init) cost 0.7 s of each of the suite's hundred-odd logins.
SetEnv SHLVL=1
EOF
cat > "$scratch/ssh/config" <<EOF
Host micarl-test
  HostName 127.0.0.1
  Port $ssh_port
  User root
  IdentityFile $scratch/ssh/key
  IdentitiesOnly yes
  StrictHostKeyChecking no
  UserKnownHostsFile $scratch/ssh/known_hosts
  BatchMode yes
  LogLevel ERROR
EOF
if [ ! -d /run/sshd ]; then mkdir -p /run/sshd && own_run_sshd=1; fi
/usr/sbin/sshd -f "$scratch/ssh/sshd_config" -E "$scratch/ssh/sshd.log" || die "sshd did not start"
track_pid "$scratch/ssh/sshd.pid"
export PARALLEL_SSH="ssh -F $scratch/ssh/config" PARALLEL_HOME=$scratch/parallel-home
wait_for 10 $PARALLEL_SSH micarl-test true || die "ssh to 127.0.0.1:$ssh_port failed"
echo "munged, slurmctld, slurmd and sshd started in $scratch"

