#!/usr/bin/env bash
# slurm-encode.sh INPUT OUT.ltmc --pieces N [recipe options] [ltmc-enc options]
#
# Encodes INPUT on a Slurm cluster: a job array encodes N pieces (ltmc-enc --frames A:B, cut at
# multiples of the GOP, so the pieces' key frames fall where a whole-file encode puts them unless
# the encoder finds cuts in the input, which start the GOP spacing again), and a
# join job that runs once every piece has succeeded (--dependency=afterok) joins them with
# ltmc-cat into OUT.ltmc. It waits for the jobs. If a piece fails, the remaining jobs are
# cancelled, the run fails with that piece's one-line message, and OUT.ltmc is not written (ltmc-cat
# writes it whole or not at all). INPUT, OUT.ltmc and the work folder must be on a file system that
# every node sees at the same path.
#
# Recipe options:
#   --pieces N          the number of pieces (fewer if the input has fewer GOPs)
#   --bin DIR           where ltmc-enc and ltmc-cat are on the nodes (default: $LTMC_BIN, else this
#                       script's folder if they are there, as installed, else the ltmc-enc on PATH)
#   --work DIR          where the run's folder (pieces, job scripts, logs) is made (default: beside
#                       OUT.ltmc); it is removed after a successful run unless --keep-work
#   --keep-work         keep the run's folder
#   --partition P, --time T, --account A, --cpus-per-task C
#                       passed to sbatch for every job; C is also the pieces' --threads unless given
#   --sbatch ARG        one more sbatch argument for every job (repeat for more), e.g. --sbatch=--qos=low
#   -y, --overwrite     replace OUT.ltmc if it exists
# Every other option goes to ltmc-enc (the same for every piece, as ltmc-cat requires), except -o,
# --frames and --report, which the recipe sets or which have no meaning for a piece.
# Environment: LTMC_SLURM_POLL, the seconds between looks at the jobs (default 2); LTMC_SLURM_GRACE,
# how long a job's exit status may take to appear on this host after the job has gone (default 30).
set -uo pipefail
me=slurm-encode

fail() {  # one line on stderr, exit status 2 (usage) unless given
  echo "$me: $1" >&2
  exit "${2:-2}"
}
absolute() { case $1 in /*) printf '%s\n' "$1" ;; *) printf '%s\n' "$PWD/$1" ;; esac; }

[ $# -ge 2 ] || fail "usage: slurm-encode.sh INPUT OUT.ltmc --pieces N [--bin DIR] [--work DIR] [--keep-work] [--partition P] [--time T] [--account A] [--cpus-per-task C] [--sbatch ARG] [-y] [ltmc-enc options]"
input=$1
output=$2
shift 2
case $input in -*) fail "the first argument is the input (a folder, pattern or point cache), not '$input'" ;; esac
case $output in -* | "") fail "the second argument is the output file OUT.ltmc, not '$output'" ;; esac

pieces="" bin=${LTMC_BIN:-} work_parent="" keep_work=0 overwrite=0 gop="" threads_given=0 cpus=""
sbatch_args=() encoder_args=()
need_value() { [ $# -ge 2 ] || fail "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case $1 in
    --pieces) need_value "$@"; pieces=$2; shift ;;
    --pieces=*) pieces=${1#*=} ;;
    --bin) need_value "$@"; bin=$2; shift ;;
    --bin=*) bin=${1#*=} ;;
    --work) need_value "$@"; work_parent=$2; shift ;;
    --work=*) work_parent=${1#*=} ;;
    --keep-work) keep_work=1 ;;
    -y | --overwrite) overwrite=1 ;;
    --partition | --time | --account) need_value "$@"; sbatch_args+=("$1=$2"); shift ;;
    --partition=* | --time=* | --account=*) sbatch_args+=("$1") ;;
    --cpus-per-task) need_value "$@"; cpus=$2; shift ;;
    --cpus-per-task=*) cpus=${1#*=} ;;
    --sbatch) need_value "$@"; sbatch_args+=("$2"); shift ;;
    --sbatch=*) sbatch_args+=("${1#*=}") ;;
    -o | --output | --output=* | --frames | --frames=* | --report | --report=* | --count-frames)
      fail "${1%%=*} is not for a piece: the recipe writes the pieces and OUT.ltmc itself" ;;
    --gop) need_value "$@"; gop=$2; encoder_args+=("$1" "$2"); shift ;;
    --gop=*) gop=${1#*=}; encoder_args+=("$1") ;;
    --threads | --threads=*) threads_given=1; encoder_args+=("$1") ;;
    *) encoder_args+=("$1") ;;
  esac
  shift
done

[ -n "$pieces" ] || fail "--pieces N is needed"
[[ $pieces =~ ^[0-9]{1,6}$ ]] && [ "$pieces" -ge 1 ] || fail "--pieces $pieces: expected a whole number from 1"
if [ -n "$cpus" ]; then
  [[ $cpus =~ ^[0-9]{1,4}$ ]] && [ "$cpus" -ge 1 ] || fail "--cpus-per-task $cpus: expected a whole number from 1"
  sbatch_args+=("--cpus-per-task=$cpus")
fi
if [ -z "$bin" ]; then  # installed, the recipe sits beside the tools (ltmc-slurm-encode)
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
  if [ -x "$here/ltmc-enc" ]; then
    bin=$here
  else
    enc_path=$(command -v ltmc-enc) || fail "ltmc-enc is not on PATH: give --bin DIR or LTMC_BIN"
    bin=$(dirname "$enc_path")
  fi
fi
bin=$(absolute "$bin")
for tool in ltmc-enc ltmc-cat; do
  [ -x "$bin/$tool" ] || fail "$bin/$tool: not found or not executable (give --bin DIR or LTMC_BIN)"
done
for tool in sbatch squeue scancel; do
  command -v "$tool" >/dev/null || fail "$tool not found: Slurm's client commands must be on PATH"
done
input=$(absolute "$input")
output=$(absolute "$output")
[ -d "$(dirname "$output")" ] || fail "$output: its folder does not exist"
[ "$overwrite" = 1 ] || [ ! -e "$output" ] || fail "$output: exists (use -y to overwrite)"

# The frame count, and the encoder options checked, before anything is submitted.
frame_count=$("$bin/ltmc-enc" "$input" --count-frames "${encoder_args[@]}" 2>&1) || fail "${frame_count%%$'\n'*}" 1
[[ $frame_count =~ ^[0-9]+$ ]] && [ "$frame_count" -ge 1 ] || fail "ltmc-enc --count-frames printed '$frame_count'" 1
if [ -z "$gop" ]; then  # ltmc-enc's default, from its help: "--gop UINT:UINT in [1 - 1048576]=150"
  gop=$("$bin/ltmc-enc" --help | sed -n 's/^ *--gop [^=]*=\([0-9][0-9]*\).*/\1/p' | head -1)
  [ -n "$gop" ] || fail "could not read ltmc-enc's default --gop from its --help; give --gop N" 1
fi
[[ $gop =~ ^[0-9]+$ ]] && [ "$gop" -ge 1 ] || fail "--gop $gop: expected a whole number from 1"

# GOPs as ltmc-enc places them (codec/encoder/gop_placement.cpp): every --gop frames, and a last
# group shorter than half a GOP joins the one before. Pieces take whole GOPs, shared out evenly.
gops=$(((frame_count + gop - 1) / gop))
[ "$gops" -gt 1 ] && [ $((2 * (frame_count - (gops - 1) * gop))) -lt "$gop" ] && gops=$((gops - 1))
if [ "$pieces" -gt "$gops" ]; then
  echo "$me: $frame_count frames make $gops GOPs of $gop frames: $gops pieces instead of $pieces" >&2
  pieces=$gops
fi
ranges=()
for ((i = 0; i < pieces; i++)); do
  first=$((i * gops / pieces * gop))
  last=$(((i + 1) * gops / pieces * gop - 1))
  [ "$i" -eq $((pieces - 1)) ] && last=$((frame_count - 1))
  ranges+=("$first:$last")
done
[ "$threads_given" = 1 ] || encoder_args+=(--threads "${cpus:-1}")

# The run's folder, on the shared file system: job scripts, pieces, logs, each job's exit status.
work_parent=$(absolute "${work_parent:-$(dirname "$output")}")
work=$(mktemp -d "$work_parent/.$(basename "$output").slurm.XXXXXX") || fail "cannot make a folder in $work_parent" 1
piece_files=()
for ((i = 0; i < pieces; i++)); do piece_files+=("$work/piece_$i.ltmc"); done
cat_overwrite=()
[ "$overwrite" = 1 ] && cat_overwrite=(-y)
{
  echo '#!/usr/bin/env bash'
  echo "# one piece of $output, written by $me: frames \${ranges[SLURM_ARRAY_TASK_ID]}"
  printf 'ranges=(%s)\n' "${ranges[*]}"
  echo 'i=$SLURM_ARRAY_TASK_ID'
  printf '%q %q --frames "${ranges[i]}" -o %q/piece_$i.ltmc -y' "$bin/ltmc-enc" "$input" "$work"
  printf ' %q' "${encoder_args[@]}"
  echo
  echo 'status=$?'
  printf 'echo $status > %q/piece_$i.status.tmp && mv %q/piece_$i.status.tmp %q/piece_$i.status\n' "$work" "$work" "$work"
  echo 'exit $status'
} > "$work/piece.sh"
{
  echo '#!/usr/bin/env bash'
  echo "# the join of $output's pieces, written by $me"
  printf '%q' "$bin/ltmc-cat"
  printf ' %q' "${piece_files[@]}" -o "$output" "${cat_overwrite[@]}"
  echo
  echo 'status=$?'
  printf 'echo $status > %q/join.status.tmp && mv %q/join.status.tmp %q/join.status\n' "$work" "$work" "$work"
  echo 'exit $status'
} > "$work/join.sh"

jobs=()
cancel_jobs() { [ ${#jobs[@]} -eq 0 ] || scancel "${jobs[@]}" 2>/dev/null; }
trap 'cancel_jobs; echo "$me: interrupted; its jobs (${jobs[*]}) are cancelled, its folder kept: $work" >&2; exit 130' INT TERM
array_job=$(sbatch --parsable --job-name=ltmc-enc-pieces --array=0-$((pieces - 1)) --output="$work/piece_%a.out" \
  "${sbatch_args[@]}" "$work/piece.sh" 2>&1) || fail "sbatch of the pieces failed: ${array_job##*$'\n'} (folder kept: $work)" 1
array_job=${array_job%%;*}  # --parsable prints JOBID[;CLUSTER]
jobs+=("$array_job")
join_job=$(sbatch --parsable --job-name=ltmc-cat --dependency=afterok:"$array_job" --kill-on-invalid-dep=yes \
  --output="$work/join.out" "${sbatch_args[@]}" "$work/join.sh" 2>&1) ||
  { cancel_jobs; fail "sbatch of the join failed: ${join_job##*$'\n'} (folder kept: $work)" 1; }
join_job=${join_job%%;*}
jobs+=("$join_job")
echo "$me: $frame_count frames in $pieces pieces (${ranges[*]}): job array $array_job, join job $join_job; folder $work" >&2

# What a job said: ltmc-enc's or ltmc-cat's one-line error if it wrote one, else its log's last line.
job_message() {  # job_message LOG STATUS
  local line
  line=$(grep -E '^ltmc-(enc|cat): ' "$1" 2>/dev/null | tail -1)
  [ -n "$line" ] || line=$(grep -v '^[[:space:]]*$' "$1" 2>/dev/null | tail -1)
  printf '%s\n' "${line:-exit status $2, nothing in its log}"
}
piece_failure() {  # prints "piece I (frames A:B) failed: MESSAGE" for the first failed piece
  local i status
  for ((i = 0; i < pieces; i++)); do
    [ -f "$work/piece_$i.status" ] || continue
    status=$(cat "$work/piece_$i.status")
    [ "$status" = 0 ] && continue
    echo "piece $i (frames ${ranges[i]}) failed: $(job_message "$work/piece_$i.out" "$status") (log: $work/piece_$i.out)"
    return 0
  done
  return 1
}

# Wait: the jobs' exit statuses are files in the run's folder, written by the jobs themselves, so
# no accounting database is needed. Slurm cancels the join when a piece fails (afterok can then
# never be met); the recipe cancels the pieces still running.
poll=${LTMC_SLURM_POLL:-2}
gone_since=""
while :; do
  if message=$(piece_failure); then
    cancel_jobs
    fail "$message" 1
  fi
  if [ -f "$work/join.status" ]; then
    status=$(cat "$work/join.status")
    [ "$status" = 0 ] || fail "the join failed: $(job_message "$work/join.out" "$status") (log: $work/join.out)" 1
    break
  fi
  # Jobs that ended without a status (cancelled, out of time, a node lost). A shared file system
  # may show a status written on another node some seconds late, so allow 30 s for it (or
  # LTMC_SLURM_GRACE).
  # squeue failing for another reason (slurmctld busy) says nothing either way.
  active=$(squeue -h -j "$array_job,$join_job" -t PD,CF,R,CG,S,RQ,RS,RH,SE -o %i 2>&1)
  squeue_status=$?
  if { [ $squeue_status -eq 0 ] && [ -z "$active" ]; } || [[ $active == *"Invalid job id"* ]]; then
    gone_since=${gone_since:-$SECONDS}
    if [ $((SECONDS - gone_since)) -ge "${LTMC_SLURM_GRACE:-30}" ]; then
      for ((i = 0; i < pieces; i++)); do
        [ -f "$work/piece_$i.status" ] ||
          fail "piece $i (frames ${ranges[i]}) ended without finishing: $(job_message "$work/piece_$i.out" none) (log: $work/piece_$i.out)" 1
      done
      fail "the join job $join_job ended without finishing: $(job_message "$work/join.out" none) (log: $work/join.out)" 1
    fi
  fi
  sleep "$poll"
done
trap - INT TERM
[ -f "$output" ] || fail "the join succeeded but $output is not there (folder kept: $work)" 1
[ "$keep_work" = 1 ] || rm -rf "$work"
echo "$me: $output: $frame_count frames from $pieces pieces" >&2
