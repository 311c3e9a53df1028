# shellcheck shell=bash
# A private single-node Slurm cluster for a test: munged, slurmctld and slurmd
# from Debian 12's packages (munge, slurmctld, slurmd, slurm-client), all
# configured and kept inside one work folder, on this host only. Sourced, not
# run. Needs root (slurmd runs jobs as their user; the cluster's SlurmUser is
# root).
#
#   source tests/slurm_lib.sh
#   slurm_start "$WORK/slurm"     # exports SLURM_CONF; returns once the node is idle
#   trap 'slurm_cleanup' EXIT     # or call slurm_cleanup from your own exit trap
#   sbatch --parsable --array=0-9%2 ...
#   slurm_stop                    # daemons stopped; WORKDIR (logs, state) kept
#
# After slurm_start: SLURM_CONF (exported), SLURM_DIR, SLURM_START_SECONDS,
# SLURM_CTLD_PORT, SLURM_SLURMD_PORT; the partition is "edl". Finished jobs
# are appended to $SLURM_DIR/log/jobcomp.txt; slurm_logs prints the daemons'
# logs.
#
# Nothing outside WORKDIR is touched: the munge key, munged's socket, seed, pid
# and log, slurm.conf, the controller's state, slurmd's spool, the logs and pid
# files are all in WORKDIR (munged's socket and slurmd's spool go to a short
# /tmp/edl-slurm.XXXXXX folder, removed at stop, only when WORKDIR's path is
# too long for unix sockets). /etc/munge and
# /etc/slurm are neither read nor written. Clients (sbatch, squeue, scontrol,
# scancel, sinfo) find the cluster through SLURM_CONF, and the munge socket
# through AuthInfo in that slurm.conf.
#
# Reliability: the ports are picked free at each start; daemons and job
# processes left by a killed earlier run in the same WORKDIR are stopped first
# (and its saved controller state discarded); a watchdog cancels the jobs and
# stops the daemons if the shell that started the cluster dies without calling
# slurm_stop (killed by a timeout, SIGKILL). One cluster per shell. A
# WORKDIR reused after a clean slurm_stop keeps its controller state (job
# ids go on, finished jobs stay visible for MinJobAge).
#
# Knobs (environment, read by slurm_start):
#   SLURM_START_TIMEOUT  seconds to wait for the node to be idle (default 30)
#   SLURM_PORT_BASE      first port tried (default 26817, below Linux's ephemeral
#                        range 32768-60999; pairs are tried upwards)
#   SLURM_CLEAR_STATE=1  start slurmctld with -c (forget jobs saved in WORKDIR/state)
#   SLURM_EXTRA_CONF     extra lines appended to slurm.conf

SLURM_DIR=""
SLURM_SHORT_DIR=""       # set when WORKDIR's path is too long for unix sockets
SLURM_WATCHDOG_PID=""
SLURM_KILLED_SOME=0

_slurm_log() { echo "slurm_lib: $*" >&2; }

# _slurm_port_free PORT: no TCP socket has PORT as its local port (TIME-WAIT
# ones aside: the daemons bind with SO_REUSEADDR).
_slurm_port_free() {
  local used
  used="$(ss -Htan exclude time-wait "( sport = :$1 )" 2>/dev/null)" || return 1
  [[ -z "$used" ]]
}

# _slurm_pick_ports: sets SLURM_CTLD_PORT and SLURM_SLURMD_PORT to two free
# consecutive ports.
_slurm_pick_ports() {
  local p base="${SLURM_PORT_BASE:-26817}"
  for ((p = base; p < base + 400; p += 2)); do
    if _slurm_port_free "$p" && _slurm_port_free "$((p + 1))"; then
      SLURM_CTLD_PORT=$p
      SLURM_SLURMD_PORT=$((p + 1))
      return 0
    fi
  done
  _slurm_log "no two free ports in $base..$((base + 400))"
  return 1
}

# _slurm_pid_ours PIDFILE: prints the pid in PIDFILE if that process is alive
# and was started by this harness for this WORKDIR (its command line names it).
_slurm_pid_ours() {
  local pid cmd
  [[ -s "$1" ]] || return 1
  pid="$(cat "$1" 2>/dev/null)" || return 1
  [[ "$pid" =~ ^[0-9]+$ ]] || return 1
  cmd="$(tr '\0' ' ' 2>/dev/null < "/proc/$pid/cmdline")" || return 1
  [[ "$cmd" == *"$SLURM_DIR/"* ]] || return 1
  echo "$pid"
}

# _slurm_alive PID: the process exists and is not a zombie (a daemon of a
# killed run is reparented to pid 1, which may be slow to reap it).
_slurm_alive() {
  local st
  kill -0 "$1" 2>/dev/null || return 1
  st="$(cat "/proc/$1/stat" 2>/dev/null)" || return 1
  st="${st##*) }"
  [[ "${st:0:1}" != Z ]]
}

# _slurm_kill_pidfile PIDFILE [GRACE_S]: SIGTERM, then SIGKILL after GRACE_S
# (default 5) if still alive; waits for the exit.
_slurm_kill_pidfile() {
  local pid grace="${2:-5}" i
  pid="$(_slurm_pid_ours "$1")" || { rm -f "$1"; return 0; }
  _slurm_alive "$pid" && SLURM_KILLED_SOME=1
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < grace * 10; i++)); do
    _slurm_alive "$pid" || break
    sleep 0.1
  done
  if _slurm_alive "$pid"; then
    kill -KILL "$pid" 2>/dev/null || true
    for ((i = 0; i < 20; i++)); do _slurm_alive "$pid" || break; sleep 0.1; done
  fi
  # Reaps it when it is this shell's child (no zombie, no "Terminated" line).
  wait "$pid" 2>/dev/null || true
  rm -f "$1"
}

# _slurm_kill_job_procs DIR: SIGKILLs what jobs of the cluster in DIR left
# behind once its daemons are gone: slurmstepd processes (they write
# DIR/log/slurmd.log) and job processes (SLURM_JOB_ID, SLURM_CLUSTER_NAME=edltest
# and SLURM_CONF=DIR/slurm.conf in their environment). Nothing else is matched.
_slurm_kill_job_procs() {
  local dir=$1 d pid comm fd env e conf job cluster killed=()
  for d in /proc/[0-9]*; do
    pid=${d#/proc/}
    [[ "$pid" != "$$" && "$pid" != "${BASHPID:-$$}" ]] || continue
    { read -r comm < "$d/comm"; } 2>/dev/null || continue
    if [[ "$comm" == slurmstepd ]]; then
      for fd in "$d"/fd/*; do
        [[ "$(readlink "$fd" 2>/dev/null)" == "$dir/log/slurmd.log" ]] && break
        fd=""
      done
      [[ -n "$fd" ]] || continue
    else
      { mapfile -d '' env < "$d/environ"; } 2>/dev/null || continue
      conf=0 job=0 cluster=0
      for e in "${env[@]}"; do
        case "$e" in
          "SLURM_CONF=$dir/slurm.conf") conf=1 ;;
          SLURM_JOB_ID=*) job=1 ;;
          SLURM_CLUSTER_NAME=edltest) cluster=1 ;;
        esac
      done
      ((conf && job && cluster)) || continue
    fi
    kill -KILL "$pid" 2>/dev/null && killed+=("$pid:$comm") && SLURM_KILLED_SOME=1
  done
  ((${#killed[@]} == 0)) || _slurm_log "killed what jobs left behind: ${killed[*]}"
  return 0
}

# _slurm_cancel_all DIR TIMEOUT_S: scancel of every job of the cluster in DIR
# (its controller must be up), then waits for them to leave squeue.
_slurm_cancel_all() {
  local dir=$1 timeout=$2 i
  SLURM_CONF="$dir/slurm.conf" scancel --quiet -u "$(id -un)" 2>/dev/null || return 0
  for ((i = 0; i < timeout * 10; i++)); do
    [[ -z "$(SLURM_CONF="$dir/slurm.conf" squeue -h -o %i 2>/dev/null | head -n 1)" ]] && return 0
    sleep 0.1
  done
  return 0
}

# _slurm_remove_short_dir: removes the short socket/spool folder of this
# WORKDIR (this run's or a killed earlier run's), if any.
_slurm_remove_short_dir() {
  local d
  d="$(cat "$SLURM_DIR/run/short_dir" 2>/dev/null)" || d=""
  [[ "$d" != /tmp/edl-slurm.* ]] || rm -rf "$d"
  rm -f "$SLURM_DIR/run/short_dir"
  SLURM_SHORT_DIR=""
}

# slurm_logs: prints the daemons' logs (for a failure message).
slurm_logs() {
  local f
  [[ -n "$SLURM_DIR" ]] || return 0
  for f in "$SLURM_DIR"/log/munged.log "$SLURM_DIR"/log/munged.out \
           "$SLURM_DIR"/log/slurmctld.log "$SLURM_DIR"/log/slurmctld.out \
           "$SLURM_DIR"/log/slurmd.log "$SLURM_DIR"/log/slurmd.out; do
    [[ -s "$f" ]] || continue
    echo "----- $f (last 40 lines)" >&2
    tail -n 40 "$f" >&2
  done
}

# _slurm_write_conf: writes $SLURM_DIR/slurm.conf.
_slurm_write_conf() {
  local node cpus mem sockets cores threads hw
  node="$(hostname -s)"
  # slurmd -C reports what slurmd will find; the node is declared exactly so
  # (a node declared bigger than it is gets drained as "Low RealMemory").
  hw="$(slurmd -C 2>/dev/null | head -n 1)"
  cpus="$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$hw")"
  mem="$(sed -n 's/.* RealMemory=\([0-9]*\).*/\1/p' <<<"$hw")"
  sockets="$(sed -n 's/.* SocketsPerBoard=\([0-9]*\).*/\1/p' <<<"$hw")"
  cores="$(sed -n 's/.* CoresPerSocket=\([0-9]*\).*/\1/p' <<<"$hw")"
  threads="$(sed -n 's/.* ThreadsPerCore=\([0-9]*\).*/\1/p' <<<"$hw")"
  [[ -n "$cpus" && -n "$mem" ]] || { _slurm_log "slurmd -C said: '$hw'"; return 1; }
  cat > "$SLURM_DIR/slurm.conf" <<EOF
# Written by tests/slurm_lib.sh: a private single-node cluster, everything in
# $SLURM_DIR.
ClusterName=edltest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$SLURM_CTLD_PORT
SlurmdPort=$SLURM_SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SLURM_MUNGE_SOCKET
StateSaveLocation=$SLURM_DIR/state
SlurmdSpoolDir=$SLURM_SPOOL
SlurmctldPidFile=$SLURM_DIR/run/slurmctld.own.pid
SlurmdPidFile=$SLURM_DIR/run/slurmd.own.pid
SlurmctldLogFile=$SLURM_DIR/log/slurmctld.log
SlurmdLogFile=$SLURM_DIR/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups: processes tracked by process group, no task binding.
ProctrackType=proctrack/pgid
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
MailProg=/bin/true
# Consumable CPUs: one-CPU tasks share the node, $cpus at once.
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
# batch_sched_delay (default 3 s) otherwise starts the next array tasks only
# every 3 s, whatever finished.
SchedulerParameters=batch_sched_delay=0
# Finished jobs (array tasks included) stay in squeue -t all / scontrol show
# job for an hour. No slurmdbd here, so sacct has nothing to read; every
# finished job (each array task) is also appended to jobcomp.txt.
MinJobAge=3600
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$SLURM_DIR/log/jobcomp.txt
ReturnToService=2
KillWait=2
InactiveLimit=0
SlurmdTimeout=30
SlurmctldTimeout=30
MessageTimeout=10
# slurmd listens on NodeAddr (127.0.0.1) only, not on every address.
# (slurmctld 22.05 still listens on 0.0.0.0; only munge-signed messages with
# this cluster's key are accepted.)
CommunicationParameters=NoInAddrAny
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus Boards=1 SocketsPerBoard=${sockets:-1} CoresPerSocket=${cores:-$cpus} ThreadsPerCore=${threads:-1} RealMemory=$mem State=UNKNOWN
PartitionName=edl Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
${SLURM_EXTRA_CONF:-}
EOF
}

# _slurm_watchdog OWNER_PID: in the background, stops this cluster's daemons
# once OWNER_PID is gone (the test was killed before slurm_stop).
_slurm_watchdog() {
  local owner=$1 dir=$SLURM_DIR shortdir=$SLURM_SHORT_DIR
  (
    set +euo pipefail
    trap '' HUP INT
    while _slurm_alive "$owner"; do sleep 1; done
    # Jobs first (their slurmstepd outlive slurmd), while the controller is up.
    _slurm_cancel_all "$dir" 8
    # The pid files are checked as in _slurm_pid_ours: only this run's daemons.
    pids=()
    for f in "$dir/run/slurmd.pid" "$dir/run/slurmctld.pid" "$dir/run/munged.pid"; do
      pid="$(cat "$f" 2>/dev/null)" || continue
      [[ "$pid" =~ ^[0-9]+$ ]] || continue
      cmd="$(tr '\0' ' ' 2>/dev/null < "/proc/$pid/cmdline")" || continue
      [[ "$cmd" == *"$dir/"* ]] || continue
      kill -TERM "$pid" 2>/dev/null && pids+=("$pid")
    done
    for ((i = 0; i < 50; i++)); do
      alive=0
      for pid in "${pids[@]}"; do _slurm_alive "$pid" && alive=1; done
      ((alive)) || break
      sleep 0.1
    done
    for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null; done
    _slurm_kill_job_procs "$dir"
    [[ -z "$shortdir" ]] || rm -rf "$shortdir"
  ) </dev/null >>"$dir/log/watchdog.log" 2>&1 &
  SLURM_WATCHDOG_PID=$!
  disown "$SLURM_WATCHDOG_PID" 2>/dev/null || true
}

# slurm_start WORKDIR: starts the cluster; exports SLURM_CONF. Returns non-zero
# (after printing the daemons' logs) if the node is not idle in time.
slurm_start() {
  local dir="${1:?slurm_start WORKDIR}" t0 timeout="${SLURM_START_TIMEOUT:-30}" state="" i c d
  t0=$(date +%s.%N)
  mkdir -p "$dir"
  SLURM_DIR="$(cd "$dir" && pwd -P)"
  for c in munged slurmctld slurmd sinfo ss; do
    command -v "$c" >/dev/null || { _slurm_log "$c not found (deploy/install-deps.sh installs it)"; return 1; }
  done
  [[ $(id -u) -eq 0 ]] || { _slurm_log "needs root (slurmd and SlurmUser=root)"; return 1; }

  # Daemons and job processes of an earlier run in this WORKDIR (a killed
  # test whose watchdog was killed too): stopped first, and the controller's
  # saved state discarded (its running jobs are gone; slurmctld would show
  # them RUNNING for minutes).
  SLURM_KILLED_SOME=0
  _slurm_kill_pidfile "$SLURM_DIR/run/slurmd.pid" 3
  _slurm_kill_pidfile "$SLURM_DIR/run/slurmctld.pid" 3
  _slurm_kill_pidfile "$SLURM_DIR/run/munged.pid" 3
  _slurm_kill_job_procs "$SLURM_DIR"
  _slurm_remove_short_dir

  mkdir -p "$SLURM_DIR"/{munge,state,log,run}
  chmod 700 "$SLURM_DIR/munge"

  # Unix socket paths have at most 107 bytes: munged's socket (plus ".lock")
  # and slurmstepd's, one per job step in SlurmdSpoolDir (HOST_JOBID.STEPID).
  # With a long WORKDIR both go to a short /tmp/edl-slurm.XXXXXX folder
  # (WORKDIR/spool links to it), removed at stop.
  local host
  host="$(hostname -s)"
  SLURM_SPOOL="$SLURM_DIR/spool"
  SLURM_MUNGE_SOCKET="$SLURM_DIR/munge/munge.socket"
  if ((${#SLURM_SPOOL} + ${#host} + 23 > 100 || ${#SLURM_MUNGE_SOCKET} > 95)); then
    SLURM_SHORT_DIR="$(mktemp -d /tmp/edl-slurm.XXXXXX)"
    echo "$SLURM_SHORT_DIR" > "$SLURM_DIR/run/short_dir"
    SLURM_SPOOL="$SLURM_SHORT_DIR/spool"
    SLURM_MUNGE_SOCKET="$SLURM_SHORT_DIR/munge.socket"
    rm -rf "$SLURM_DIR/spool"
    ln -s "$SLURM_SPOOL" "$SLURM_DIR/spool"
  elif [[ -L "$SLURM_DIR/spool" ]]; then
    rm -f "$SLURM_DIR/spool"
  fi
  mkdir -p "$SLURM_SPOOL"

  # munge: a fresh key (only this cluster's daemons and clients share it).
  if [[ ! -s "$SLURM_DIR/munge/munge.key" ]]; then
    (umask 077; head -c 1024 /dev/urandom > "$SLURM_DIR/munge/munge.key")
  fi
  chmod 400 "$SLURM_DIR/munge/munge.key"
  rm -f "$SLURM_MUNGE_SOCKET" "$SLURM_MUNGE_SOCKET.lock"
  # --force: munged otherwise refuses a socket whose folders are not
  # executable by all (a mktemp folder is 0700); every user of it is root.
  munged --foreground --force \
    --key-file="$SLURM_DIR/munge/munge.key" --socket="$SLURM_MUNGE_SOCKET" \
    --pid-file="$SLURM_DIR/munge/munged.pid" --seed-file="$SLURM_DIR/munge/munged.seed" \
    --log-file="$SLURM_DIR/log/munged.log" --num-threads=4 \
    </dev/null >"$SLURM_DIR/log/munged.out" 2>&1 &
  echo $! > "$SLURM_DIR/run/munged.pid"
  for ((i = 0; i < 100; i++)); do
    [[ -S "$SLURM_MUNGE_SOCKET" ]] && munge -s x -S "$SLURM_MUNGE_SOCKET" </dev/null 2>/dev/null \
      | unmunge -S "$SLURM_MUNGE_SOCKET" >/dev/null 2>&1 && break
    _slurm_alive "$(cat "$SLURM_DIR/run/munged.pid")" || break
    sleep 0.1
  done
  if ((i == 100)) || ! _slurm_alive "$(cat "$SLURM_DIR/run/munged.pid")"; then
    _slurm_log "munged did not start"
    slurm_logs
    slurm_stop
    return 1
  fi

  _slurm_pick_ports || { slurm_stop; return 1; }
  _slurm_write_conf || { slurm_stop; return 1; }
  export SLURM_CONF="$SLURM_DIR/slurm.conf"

  _slurm_watchdog "$$"

  local clear=()
  [[ "${SLURM_CLEAR_STATE:-}" != 1 ]] || clear=(-c)
  if ((SLURM_KILLED_SOME)); then
    _slurm_log "stopped what a killed earlier run in $SLURM_DIR left; its saved jobs are discarded"
    clear=(-c)
  fi
  # -D: in the foreground of a background process, so its pid is ours.
  slurmctld -D -f "$SLURM_CONF" "${clear[@]}" </dev/null >"$SLURM_DIR/log/slurmctld.out" 2>&1 &
  echo $! > "$SLURM_DIR/run/slurmctld.pid"
  slurmd -D -f "$SLURM_CONF" -N "$(hostname -s)" </dev/null >"$SLURM_DIR/log/slurmd.out" 2>&1 &
  echo $! > "$SLURM_DIR/run/slurmd.pid"

  local deadline
  deadline=$(($(date +%s) + timeout))
  while (($(date +%s) < deadline)); do
    state=""
    # sinfo before slurmctld listens waits a second or more to retry.
    if [[ -n "$(ss -Htln "( sport = :$SLURM_CTLD_PORT )" 2>/dev/null)" ]]; then
      state="$(sinfo -h -N -p edl -o '%t' 2>/dev/null | head -n 1 || true)"
    fi
    # idle; or busy with jobs recovered from WORKDIR/state (a restart): the
    # node has registered and takes jobs. "idle*" etc.: not responding yet.
    [[ "$state" == idle || "$state" == mix || "$state" == alloc ]] && break
    for d in slurmctld slurmd; do
      if ! _slurm_alive "$(cat "$SLURM_DIR/run/$d.pid")"; then
        _slurm_log "$d exited during start-up"
        slurm_logs
        slurm_stop
        return 1
      fi
    done
    sleep 0.1
  done
  if [[ "$state" != idle && "$state" != mix && "$state" != alloc ]]; then
    _slurm_log "node not idle after ${timeout}s (sinfo state: '${state:-none}')"
    sinfo -N -l >&2 2>&1 || true
    slurm_logs
    slurm_stop
    return 1
  fi
  SLURM_START_SECONDS="$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}')"
  _slurm_log "cluster up in ${SLURM_START_SECONDS}s (SLURM_CONF=$SLURM_CONF, ports $SLURM_CTLD_PORT/$SLURM_SLURMD_PORT)"
}

# slurm_stop: cancels this cluster's jobs, stops slurmd, slurmctld and munged
# and waits for them. WORKDIR (logs, state, jobcomp.txt) is kept. Safe to call
# twice, or when slurm_start failed half-way.
slurm_stop() {
  local i
  [[ -n "$SLURM_DIR" ]] || return 0
  # Jobs still running would leave slurmstepd and their processes behind.
  if [[ -n "$(_slurm_pid_ours "$SLURM_DIR/run/slurmctld.pid")" && -s "$SLURM_DIR/slurm.conf" ]]; then
    if [[ -n "$(SLURM_CONF="$SLURM_DIR/slurm.conf" squeue -h -o %i 2>/dev/null | head -n 1)" ]]; then
      _slurm_cancel_all "$SLURM_DIR" 10
    fi
  fi
  _slurm_kill_pidfile "$SLURM_DIR/run/slurmd.pid" 5
  _slurm_kill_pidfile "$SLURM_DIR/run/slurmctld.pid" 5
  _slurm_kill_pidfile "$SLURM_DIR/run/munged.pid" 3
  _slurm_kill_job_procs "$SLURM_DIR"
  if [[ -n "$SLURM_WATCHDOG_PID" ]]; then
    kill "$SLURM_WATCHDOG_PID" 2>/dev/null || true
    SLURM_WATCHDOG_PID=""
  fi
  _slurm_remove_short_dir
}

# slurm_cleanup: for an EXIT trap; keeps the exit status.
slurm_cleanup() {
  local rc=$?
  slurm_stop || true
  return "$rc"
}
