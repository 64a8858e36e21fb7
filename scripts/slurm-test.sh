#!/usr/bin/env bash
# scripts/slurm-test.sh [OHREF]: runs docs/batches.md's Slurm lines on a real Slurm cluster of one
# node (this machine), started here and stopped at the end (docs/batches.md "How this page's lines
# are tested").
#   scripts/slurm-test.sh build/ohref
# Installs Debian's slurmctld, slurmd, slurm-client and munge (scripts/install-packages.sh), writes
# a slurm.conf for one node with this machine's CPUs on localhost into its own temporary folder (no
# systemd, cgroups or accounting), starts munged, slurmctld and slurmd as its own processes, then
# submits the doc's job scripts and submission lines, taken from docs/batches.md itself:
#   - the golden check as an array of 4 and `golden merge` after it: the merged lines and exit code
#     are those of one unsharded `golden check`;
#   - a sequence of 12 frames as an array of 3, one task cancelled after its first frame and the
#     array submitted again (`--resume`): the frames are byte for byte those of one process.
# Three values of the doc's scripts are set to this machine, each checked to occur once: the
# CPUs per task (the node's CPUs), and the sequence's frame range (0:11) and array (0-2).
# The whole run is bounded (OHREF_SLURM_TEST_TIMEOUT seconds, default 360); on any failure it prints
# the daemons' logs and the jobs' output. Needs root (or sudo) for apt-get; the daemons run as root.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)

# The bound on the whole run. timeout signals its process group, so the daemons run in sessions of
# their own (setsid) and are stopped by the trap below, after the jobs are cancelled.
if [[ -z ${OHREF_SLURM_TEST_BOUNDED:-} ]]; then
  export OHREF_SLURM_TEST_BOUNDED=1
  exec timeout --kill-after=30 "${OHREF_SLURM_TEST_TIMEOUT:-360}" "$0" "$@"
fi

ohref=$(realpath "${1:-$repo/build/ohref}")
[[ -x $ohref ]] || { echo "slurm-test: $ohref: no ohref binary (build it first)" >&2; exit 2; }
doc=$repo/docs/batches.md

. "$repo/scripts/install-packages.sh"
install_packages slurmctld slurmd slurm-client munge

tmp=$(mktemp -d "${TMPDIR:-/tmp}/ohref-slurm-test-$$.XXXXXX")
sub=$tmp/submit   # the submit directory: SLURM_SUBMIT_DIR, as a clone's root in the doc
pids=()           # munged, slurmctld, slurmd
jobs_submitted=()
say() { echo "slurm-test: $*"; }
fail() { echo "slurm-test: FAIL: $*" >&2; exit 1; }

print_logs() {
  local f
  for f in "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/munged.log "$sub"/*.log "$sub"/slurm-*.out; do
    [[ -f $f ]] || continue
    echo "===== ${f#"$tmp"/} (last 150 lines) =====" >&2
    tail -n 150 "$f" >&2
  done
}

cleanup() {
  local status=$? pid
  trap - EXIT TERM INT
  ((status == 0)) || print_logs
  if ((${#jobs_submitted[@]})) && [[ -n ${SLURM_CONF:-} ]]; then
    scancel "${jobs_submitted[@]}" 2>/dev/null || true
    for _ in $(seq 20); do
      [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break
      sleep 0.5
    done
  fi
  # Stop them in the reverse order of their start, each by its PID.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    pid=${pids[i]}
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  rm -rf "$tmp"
  ((status == 0)) && say "PASS" || echo "slurm-test: FAILED (exit $status)" >&2
  exit "$status"
}
trap cleanup EXIT
trap 'echo "slurm-test: stopped by a signal (the ${OHREF_SLURM_TEST_TIMEOUT:-360} s bound?)" >&2; exit 143' TERM INT

# A port nothing listens on, from FIRST up (another run of this script may hold its neighbours):
# a connection to it is refused (bash's /dev/tcp, so no iproute2 is needed).
free_port() {
  local p
  for ((p = $1; p < $1 + 500; p++)); do
    (: < /dev/tcp/127.0.0.1/"$p") 2>/dev/null || { echo "$p"; return; }
  done
  fail "no free TCP port from $1"
}

# --- munge and Slurm, all in $tmp --------------------------------------------------------------
# munged wants its socket's folder searchable by all and its key private.
mkdir -p "$tmp"/munge "$tmp"/key "$tmp"/state "$tmp"/spool "$sub"
chmod 755 "$tmp" "$tmp"/munge
chmod 700 "$tmp"/key
mungekey --create --keyfile="$tmp"/key/munge.key
setsid munged --foreground --socket="$tmp"/munge/munge.sock --key-file="$tmp"/key/munge.key \
  --pid-file="$tmp"/munge/munged.pid --seed-file="$tmp"/munge/munged.seed --log-file="$tmp"/munged.log \
  > "$tmp"/munged.log 2>&1 &
pids+=($!)

cpus=$(nproc)
ctld_port=$(free_port $((20000 + $$ % 20000)))
slurmd_port=$(free_port $((ctld_port + 1)))
export SLURM_CONF=$tmp/slurm.conf
cat > "$SLURM_CONF" <<EOF
# One node, this machine, for scripts/slurm-test.sh: no systemd, cgroups or accounting.
ClusterName=ohref-test
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.sock
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MailProg=/bin/true
KillWait=10
MinJobAge=3600
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
NodeName=localhost CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
for _ in $(seq 50); do [[ -S $tmp/munge/munge.sock ]] && break; sleep 0.2; done
[[ -S $tmp/munge/munge.sock ]] || fail "munged did not start"
setsid slurmctld -D -f "$SLURM_CONF" > "$tmp"/slurmctld.out 2>&1 &
pids+=($!)
setsid slurmd -D -N localhost -f "$SLURM_CONF" > "$tmp"/slurmd.out 2>&1 &
pids+=($!)
for _ in $(seq 60); do
  [[ $(sinfo -h -N -o %T 2>/dev/null) == idle ]] && break
  kill -0 "${pids[1]}" 2>/dev/null || fail "slurmctld exited: $(cat "$tmp"/slurmctld.out)"
  kill -0 "${pids[2]}" 2>/dev/null || fail "slurmd exited: $(cat "$tmp"/slurmd.out)"
  sleep 0.5
done
[[ $(sinfo -h -N -o %T 2>/dev/null) == idle ]] || fail "the node is not idle after 30 s: $(sinfo -N 2>&1)"
say "Slurm $(sinfo -V | cut -d' ' -f2) up: node localhost, $cpus CPUs, ports $ctld_port/$slurmd_port"

# --- the doc's lines ----------------------------------------------------------------------------
# doc_block HEADING N: the Nth ```bash block of docs/batches.md's section HEADING (up to the next
# heading of its level or above).
doc_block() {
  awk -v heading="$1" -v n="$2" '
    /^```/ && !fenced { fenced = 1; if (inside && $0 == "```bash" && ++count == n) printing = 1; next }
    /^```$/ && fenced { fenced = 0; if (printing) exit; next }
    printing { print; next }
    fenced { next }
    $0 == heading { level = index($0, " "); inside = 1; next }
    inside && /^#+ / && index($0, " ") <= level { exit }
  ' "$doc"
}
# override FILE ERE NEW: the doc's one line matching ERE gets NEW for it (a value for this machine).
override() {
  local n
  n=$(grep -cE -- "$2" "$1" || true)
  [[ $n == 1 ]] || fail "$(basename "$1") from docs/batches.md: expected one line matching '$2', found $n: update $0"
  sed -E -i "s/$2/$3/" "$1"
  say "$(basename "$1"): $2 -> $3 (this machine)"
}
# extract NAME HEADING N: a doc block into $sub/NAME, failing when it is missing.
extract() {
  doc_block "$2" "$3" > "$sub/$1"
  [[ -s $sub/$1 ]] || fail "docs/batches.md: no bash block $3 under '$2'"
}
extract golden.sbatch "### Slurm job array" 1
extract golden-submit.sh "### Slurm job array" 2
extract seq.sbatch "## A sequence in N shards" 1
extract seq-submit.sh "## A sequence in N shards" 2
override "$sub"/golden.sbatch '--cpus-per-task=[0-9]+' "--cpus-per-task=$cpus"
override "$sub"/seq.sbatch '--cpus-per-task=[0-9]+' "--cpus-per-task=$cpus"
override "$sub"/seq.sbatch '--frames 0:239 ' '--frames 0:11 '
override "$sub"/seq.sbatch '--array=0-3$' '--array=0-2'

# The submit directory stands for a clone: build/ohref, golden/, and the shared folder beside
# it (ohref resolves the golden jobs' ../shared paths from the clone's root, not through links).
mkdir -p "$sub"/build
ln -s "$ohref" "$sub"/build/ohref
ln -s "$repo"/golden "$sub"/golden
if [[ -d $repo/../shared ]]; then ln -s "$(cd "$repo"/../shared && pwd)" "$tmp"/shared; fi

# submitted FILE: the job ids of the "Submitted batch job N" lines in FILE, in order.
submitted() { sed -nE 's/^Submitted batch job ([0-9]+)$/\1/p' "$1"; }
# tasks ID: "TASK STATE EXIT" for each task of job ID ("-" for a job that is no array), by task.
tasks() {
  scontrol -o show job "$1" | awk '{
    delete f
    for (i = 1; i <= NF; i++) { k = substr($i, 1, index($i, "=") - 1); f[k] = substr($i, index($i, "=") + 1) }
    print (f["ArrayTaskId"] == "" ? "-" : f["ArrayTaskId"]), f["JobState"], f["ExitCode"]
  }' | sort -n
}
# wait_jobs ID...: until no task of the jobs is pending or running; fails when the node goes down.
wait_jobs() {
  local id busy
  while :; do
    busy=0
    for id; do
      tasks "$id" | grep -qE ' (PENDING|CONFIGURING|RUNNING|COMPLETING|SUSPENDED|REQUEUED|RESIZING|SIGNALING|STAGE_OUT) ' && busy=1
    done
    ((busy)) || return 0
    if sinfo -h -N -o %T | grep -qE 'down|drain|fail'; then fail "the node is $(sinfo -h -N -o '%T: %E')"; fi
    sleep 0.5
  done
}
# golden_lines FILE: the verdict lines of a golden check or merge, without the timings.
golden_lines() { grep -E '^(golden: |  compare: )' "$1" | sed -E 's/ \([0-9.]+ s\)$//'; }

cd "$sub"
# --- the golden check: an array of 4, then the merge ----------------------------------------------
start=$SECONDS
jobid=
{ . ./golden-submit.sh; } > golden-submit.out
merge_id=$(submitted golden-submit.out)
[[ -n $jobid && -n $merge_id ]] || fail "golden-submit.sh: no job ids ($(cat golden-submit.out))"
jobs_submitted+=("$jobid" "$merge_id")
wait_jobs "$jobid" "$merge_id"
shard_tasks=$(tasks "$jobid")
say "golden array $jobid:" $shard_tasks
[[ $(echo "$shard_tasks" | cut -d' ' -f1 | tr '\n' ' ') == "0 1 2 3 " ]] || fail "golden array: tasks $shard_tasks"
shard_verdict=0
while read -r t state code; do
  case $state/$code in
    COMPLETED/0:0) ;;
    FAILED/1:0) shard_verdict=1 ;;   # that shard's scenes differ: its own verdict
    *) fail "golden shard task $t: $state, exit $code (golden-$t.log)" ;;
  esac
  report=reports/shard-$t.json
  [[ -f $report ]] || fail "task $t wrote no $report"
  # Which shard the task took, from its report: index t of 4.
  taken=$(tr -d ' \n' < "$report" | grep -oE '"shard":\{[^}]*\}' || true)
  [[ $taken == *'"index":'$t[,}]* && $taken == *'"count":4'[,}]* ]] || fail "$report: not shard $t/4: $taken"
done <<< "$shard_tasks"
read -r _ merge_state merge_code <<< "$(tasks "$merge_id")"
[[ $merge_state == COMPLETED || $merge_state == FAILED ]] || fail "merge job $merge_id: $merge_state $merge_code"
merge_exit=${merge_code%%:*}
say "golden merge $merge_id: $merge_state, exit $merge_exit ($((SECONDS - start)) s for the array and the merge)"

# The same check in one process, its report beside the shards' (a mismatch's EXR path is then the same).
plain_exit=0
build/ohref golden check --report reports/all.json > golden-plain.log 2>&1 || plain_exit=$?
golden_lines golden-plain.log > plain.lines
golden_lines slurm-"$merge_id".out > merged.lines
if ! diff -u plain.lines merged.lines >&2; then fail "the merged verdict's lines differ from one golden check's (above: - one process, + merged)"; fi
[[ $merge_exit == "$plain_exit" ]] || fail "golden merge exit $merge_exit, one golden check exit $plain_exit"
[[ $shard_verdict == "$plain_exit" ]] || fail "the shards' own verdicts give $shard_verdict, one golden check $plain_exit"
[[ -s plain.lines ]] || fail "no golden lines"
say "golden: merged verdict = one check: exit $plain_exit, $(wc -l < plain.lines) lines: $(tail -n 1 plain.lines)"

# --- the sequence: an array of 3, one task cancelled, the array submitted again ------------------
start=$SECONDS
# Each frame long enough (~0.5 s here) that the cancel lands between two frames of a task.
cat > job.json <<'EOF'
{ "output": { "width": 640, "height": 360 }, "quality": "medium" }
EOF
# submit_seq VAR: runs the doc's submission line of the sequence; VAR = the array's job id.
submit_seq() {
  local id
  bash seq-submit.sh > "$sub/$1.out"
  id=$(submitted "$sub/$1.out")
  [[ -n $id ]] || fail "seq-submit.sh: no job id ($(cat "$sub/$1.out"))"
  jobs_submitted+=("$id")
  printf -v "$1" %s "$id"
}
submit_seq seq_id
# Task 1 (shard 1/3: frames 1, 4, 7, 10) is cancelled as soon as its first frame is written.
for _ in $(seq 600); do
  [[ -f out/f.0001.exr ]] && break
  tasks "$seq_id" | grep -qE '^1 (COMPLETED|FAILED|CANCELLED)' && break
  sleep 0.1
done
[[ -f out/f.0001.exr ]] || fail "sequence task 1 wrote no first frame: $(tasks "$seq_id" | tr '\n' ' ')"
scancel "${seq_id}_1"
wait_jobs "$seq_id"
seq_tasks=$(tasks "$seq_id")
say "sequence array $seq_id, task 1 cancelled:" $seq_tasks
[[ $(echo "$seq_tasks" | sed -n 1p) == "0 COMPLETED 0:0" && $(echo "$seq_tasks" | sed -n 3p) == "2 COMPLETED 0:0" ]] ||
  fail "sequence tasks 0 and 2: $seq_tasks"
[[ $(echo "$seq_tasks" | sed -n 2p) == "1 CANCELLED "* ]] || fail "sequence task 1 was not cancelled: $seq_tasks"
# A frame counts as done when its EXR and its PNG exist (what --resume skips).
missing=0
for f in 1 4 7 10; do
  [[ -f $(printf 'out/f.%04d.exr' "$f") && -f $(printf 'out/f.%04d.png' "$f") ]] || missing=$((missing + 1))
done
((missing > 0)) || fail "task 1 had written all its frames before the cancel: make job.json's frames slower"
grep -q 'ohref: interrupted: no partial output was left' slurm-"${seq_id}_1".out ||
  fail "the cancelled task's ohref did not stop on Slurm's SIGTERM: $(cat slurm-"${seq_id}_1".out)"
temporaries=$(find out -name '*.tmp-*')
[[ -z $temporaries ]] || fail "the cancelled task left temporaries: $temporaries"
say "task 1 cancelled with $missing of its 4 frames missing"

submit_seq resume_id
wait_jobs "$resume_id"
resume_tasks=$(tasks "$resume_id")
say "sequence array $resume_id, submitted again:" $resume_tasks
[[ $(echo "$resume_tasks" | tr '\n' ' ') == "0 COMPLETED 0:0 1 COMPLETED 0:0 2 COMPLETED 0:0 " ]] || fail "resubmitted sequence: $resume_tasks"
# --resume: tasks 0 and 2 render nothing, task 1 only its missing frames.
for t in 0 1 2; do
  want=0
  ((t == 1)) && want=$missing
  grep -q "rendered $want frames of 0:11 shard $t/3" slurm-"${resume_id}_$t".out ||
    fail "resubmitted task $t: expected 'rendered $want frames of 0:11 shard $t/3': $(cat slurm-"${resume_id}_$t".out)"
done

# The same frames in one process: every file byte for byte.
mkdir single
build/ohref render job.json --frames 0:11 --fps 24 -o 'single/f.%04d.exr' --quiet > single.log 2>&1 ||
  fail "one-process render: $(cat single.log)"
[[ $(ls out) == "$(ls single)" ]] || fail "the array's files differ from one process's: $(diff <(ls out) <(ls single) | tr '\n' ' ')"
[[ $(ls out | wc -l) == 24 ]] || fail "expected 12 EXRs and 12 PNGs: $(ls out | tr '\n' ' ')"
for f in single/*; do cmp "$f" "out/${f#single/}" || fail "out/${f#single/} differs from one process's"; done
say "sequence: 12 frames (EXR and PNG) of 3 array tasks, one cancelled and resumed, = one process ($((SECONDS - start)) s)"
