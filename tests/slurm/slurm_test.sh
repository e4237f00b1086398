#!/usr/bin/env bash
# The Slurm recipes (scripts/slurm/) on a real single-node Slurm cluster on localhost: munged,
# slurmctld and slurmd started here as plain processes (config in a temp dir, proctrack/linuxproc,
# task/none), a 4-shard `nav eval`, a 4-shard `experiment`, a 2-shard `shapes scenario` and a
# 2-shard `landmark eval` (one run: shard 1 has none) submitted through sbatch as job arrays
# with their merge jobs (afterok), the merged outputs compared with the one-machine runs byte
# for byte, the DAgger chain (dagger.sh) compared with the one-machine `nav train --dagger 2`,
# the recognition chain (recognition.sh: sharded `shapes dataset`s, then a sharded grid on
# them) compared with the one-machine commands, then every daemon stopped by its pid.
#   tests/slurm/slurm_test.sh SONARVISION_BIN SOURCE_DIR
set -euo pipefail
bin=$(realpath "$1")
src=$(realpath "$2")
fail() {
  echo "slurm test: $*" >&2
  exit 1
}
for tool in munged munge slurmctld slurmd sbatch sinfo scontrol; do
  command -v "$tool" >/dev/null ||
    fail "cannot start the cluster: '$tool' not found (apt-get install slurm-wlm munge; scripts/test.sh does)"
done
T=$(mktemp -d /tmp/sv_slurm.XXXXXX)
chmod 755 "$T"
pids=()
stop() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$T"
}
trap stop EXIT
free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
logs() { tail -n 15 "$T"/log/* 2>/dev/null | sed 's/^/  /' >&2; }

# munge: a fresh key, a socket of our own.
mkdir -p "$T/munge" "$T/log" "$T/state" "$T/spool"
chmod 700 "$T/munge"
mkdir -p "$T/sock" && chmod 755 "$T/sock"
head -c 1024 /dev/urandom >"$T/munge/munge.key"
chmod 600 "$T/munge/munge.key"
munged -F -f --socket="$T/sock/munge" --key-file="$T/munge/munge.key" \
  --log-file="$T/log/munged.log" --pid-file="$T/munge/munged.pid" --seed-file="$T/munge/seed" \
  >"$T/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$T/sock/munge" ] && break; sleep 0.1; done
munge -S "$T/sock/munge" -n | unmunge -S "$T/sock/munge" >/dev/null ||
  { logs; fail "cannot start the cluster: munged does not answer on $T/sock/munge"; }

host=$(hostname -s)
cat >"$T/slurm.conf" <<CONF
ClusterName=svtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/sock/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=sv Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$T/slurm.conf
slurmctld -D -c -f "$SLURM_CONF" >"$T/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" >"$T/log/slurmd.out" 2>&1 &
pids+=($!)
up=""
for _ in $(seq 120); do
  if sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then up=1 && break; fi
  sleep 0.5
done
[ -n "$up" ] || { logs; fail "cannot start the cluster: the node did not come up in 60 s (as $(id -un))"; }
echo "cluster up: $(sinfo -h -o '%P %D %T %c CPUs')"

# Waits for job $1 to leave the queue; fails unless it COMPLETED.
wait_job() {
  local state=""
  for _ in $(seq 1200); do
    state=$(scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1 | cut -d= -f2)
    case "$state" in
      COMPLETED) return 0 ;;
      FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | DEADLINE)
        cat "$2"/slurm-*.out >&2 2>/dev/null || true
        fail "job $1 ended $state" ;;
    esac
    sleep 0.5
  done
  fail "job $1 still $state after 600 s"
}

# Compares two output trees: the same files, each byte for byte.
same_tree() {
  python3 - "$1" "$2" <<'PY'
import pathlib, sys
a, b = (pathlib.Path(x) for x in sys.argv[1:3])
def files(d): return sorted(p.relative_to(d) for p in d.rglob("*") if p.is_file())
fa, fb = files(a), files(b)
if fa != fb: sys.exit(f"different files: {sorted(set(map(str, fa)) ^ set(map(str, fb)))}")
for f in fa:
    x, y = (a / f).read_bytes(), (b / f).read_bytes()
    if x != y: sys.exit(f"{f} differs")
print(f"{len(fa)} files the same")
PY
}

export SV_BIN=$bin
submit() { bash "$src/scripts/slurm/submit.sh" "$@"; }

nav=(nav eval --runs 3 --seed 1)
"$bin" "${nav[@]}" --out "$T/nav-one" >/dev/null
job=$(submit 4 "$T/nav" "${nav[@]}")
wait_job "$job" "$T/nav"
same_tree "$T/nav-one" "$T/nav/merged" || fail "nav eval: merged differs from the one-machine run"

exp=(experiment "$src/data/shapes/ultrasonic.arff" --runs 4 --folds 3 --lr 0.3 --epochs 5,20 --baseline 0.3,5)
"$bin" "${exp[@]}" --out "$T/exp-one" >/dev/null
rm -rf "$T/exp-one/cells" "$T/exp-one/experiment.json"
job=$(submit 4 "$T/exp" "${exp[@]}")
wait_job "$job" "$T/exp"
same_tree "$T/exp-one" "$T/exp/merged" || fail "experiment: merged differs from the one-machine run"
for cmd in "shapes scenario ru --runs 3 --seed 1" "landmark eval --world random --runs 1 --seed 2"; do
  read -r -a args <<<"$cmd"
  name=${args[0]}
  "$bin" "${args[@]}" --out "$T/$name-one" >/dev/null
  job=$(submit 2 "$T/$name" "${args[@]}")
  wait_job "$job" "$T/$name"
  same_tree "$T/$name-one" "$T/$name/merged" || fail "$cmd: merged differs from the one-machine run"
done
# The recognition chain (recognition.sh): two data sets of 2 shards each, merged, then a
# 2-shard grid on them; the data sets against the one-machine `shapes dataset`, the grid
# against the one-machine `experiment` on the merged files.
# (Ruc's 2 samples take its first 3 runs: RUNS_IMAGE=3 runs no more than they need.)
"$bin" shapes dataset --scenario ru --samples 4 --out "$T/ru-one.arff" >/dev/null
"$bin" shapes dataset --scenario ruc --samples 2 --camera clean --jobs 1 --out "$T/ruc-one.arff" >/dev/null
grid=(--runs 1 --folds 2 --lr 0.3 --epochs 5 --baseline 0.3,5)
job=$(SAMPLES_RU=4 RUNS_RU=12 SAMPLES_IMAGE=2 RUNS_IMAGE=3 DATASET="--camera clean" GRID_SHARDS=2 \
  EXPERIMENT="${grid[*]}" bash "$src/scripts/slurm/recognition.sh" 2 "$T/rec")
wait_job "$job" "$T/rec"
cmp "$T/ru-one.arff" "$T/rec/ultrasonic.arff" || fail "recognition chain: ultrasonic.arff differs"
cmp "$T/ruc-one.arff" "$T/rec/image.arff" || fail "recognition chain: image.arff differs"
"$bin" experiment "$T/rec/image.arff" "$T/rec/ultrasonic.arff" "${grid[@]}" --out "$T/grid-one" >/dev/null
rm -rf "$T/grid-one/cells" "$T/grid-one/experiment.json"
same_tree "$T/grid-one" "$T/rec/grid/merged" || fail "recognition chain: the grid differs"
# The DAgger chain: 2 rounds, each collected in 2 shards, merged, trained.
"$bin" nav train --runs 1 --dagger-runs 1 --epochs 5 --dagger 2 --out "$T/dagger-one.json" 2>/dev/null >/dev/null
job=$(RUNS=1 DAGGER_RUNS=1 TRAIN="--epochs 5" bash "$src/scripts/slurm/dagger.sh" 2 "$T/dagger" 2)
wait_job "$job" "$T/dagger"
cmp "$T/dagger-one.json" "$T/dagger/model-2.json" || fail "DAgger chain: model-2.json differs from the one-machine model"
echo "DAgger chain: model-2.json the same"
echo "slurm test: passed"
