#!/usr/bin/env bash
# The Slurm recipe (issue 24), apps/cluster/slurm-encode.sh, on a one-node Slurm cluster that this
# test starts on 127.0.0.1 and stops again (tests/slurm_cluster.sh): the joined file decodes to
# exactly the bytes of its pieces decoded one after another, and a failing piece fails the recipe
# with that piece's message, leaving no output. Skipped (77) where Slurm is not installed.
# Usage: slurm_encode.sh TOOLS_DIR SAMPLE_DIR RECIPE
set -u
tools=$(cd "$1" && pwd)
sample=$2
recipe=$3
for daemon in slurmctld slurmd munged sbatch; do
  command -v "$daemon" >/dev/null || PATH=$PATH:/usr/sbin command -v "$daemon" >/dev/null ||
    { echo "skipped: $daemon is not installed (bash .ci/install-deps --slurm)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "skipped: the test cluster runs its daemons as root (SlurmUser=root)"; exit 77; }
export PATH=$PATH:/usr/sbin
here=$(dirname "$0")
source "$here/contract_checks.sh"
source "$here/slurm_cluster.sh"
trap 'slurm_cluster_stop; rm -rf "$work"' EXIT  # the daemons end even when a check fails
started=$SECONDS
slurm_cluster_start "$work/cluster" || exit 1
echo "ok   the cluster is up ($((SECONDS - started)) s)"
export LTMC_SLURM_POLL=0.5
fast=(--gop 8 --clusters 8)
run() { "$recipe" "$@" --bin "$tools" "${fast[@]}"; }

# The sample's 40 frames are five GOPs of 8: pieces of 1, 2 and 2 GOPs, frames 0-7, 8-23, 24-39.
mkdir "$work/runs"
check "3 pieces on the cluster, joined" run "$sample" "$work/all.ltmc" --pieces 3 --work "$work/runs" --keep-work
run_dir=$(echo "$work"/runs/.all.ltmc.slurm.*)
check "  ... each piece its GOPs' frames" \
  bash -c "'$tools/ltmc-info' '$run_dir/piece_0.ltmc' | grep -q ' 8 frames at' && '$tools/ltmc-info' '$run_dir/piece_1.ltmc' | grep -q ' 16 frames at' && '$tools/ltmc-info' '$run_dir/piece_2.ltmc' | grep -q ' 16 frames at'"
check "  ... the key frames of a whole-file encode" \
  bash -c "'$tools/ltmc-info' '$work/all.ltmc' | grep -q 'key frames at: 0 8 16 24 32$'"
for i in 0 1 2; do "$tools/ltmc-dec" --stream "$run_dir/piece_$i.ltmc" >> "$work/pieces.raw"; done
check "the joined file decodes to the pieces' bytes, one after another" \
  bash -c "'$tools/ltmc-dec' --stream '$work/all.ltmc' | cmp -s - '$work/pieces.raw' && [ -s '$work/pieces.raw' ]"
for range in 0:7 8:23 24:39; do
  "$tools/ltmc-enc" "$sample" --frames $range -o "$work/local_$range.ltmc" "${fast[@]}" --threads 1 >/dev/null
done
"$tools/ltmc-cat" "$work/local_0:7.ltmc" "$work/local_8:23.ltmc" "$work/local_24:39.ltmc" -o "$work/local.ltmc" >/dev/null
check "  ... and is the file of the same pieces encoded here and joined" cmp -s "$work/all.ltmc" "$work/local.ltmc"

check "an existing output is refused before anything is submitted, in one line" \
  bash -c "! '$recipe' '$sample' '$work/all.ltmc' --pieces 3 --bin '$tools' 2>'$work/err' && [ \$(wc -l < '$work/err') -eq 1 ] && grep -q 'exists (use -y' '$work/err' && cmp -s '$work/all.ltmc' '$work/local.ltmc'"
check "a bad encoder option is refused before anything is submitted, in one line" \
  bash -c "! '$recipe' '$sample' '$work/bad.ltmc' --pieces 3 --bin '$tools' --clusters many 2>'$work/err' && [ \$(wc -l < '$work/err') -eq 1 ] && grep -q -- '--clusters' '$work/err' && [ ! -e '$work/bad.ltmc' ]"
check "-y replaces the output, and the run's folder goes afterwards" \
  bash -c "'$recipe' '$sample' '$work/all.ltmc' --pieces 2 -y --bin '$tools' ${fast[*]} 2>'$work/err' && '$tools/ltmc-info' '$work/all.ltmc' | grep -q 'key frames at: 0 8 16 24 32$' && ! ls -a '$work' | grep -q slurm"
mkdir "$work/installed"  # as cmake --install lays it out: the recipe beside the tools
ln -s "$tools/ltmc-enc" "$tools/ltmc-cat" "$work/installed/"
cp "$recipe" "$work/installed/ltmc-slurm-encode"
check "more pieces than GOPs: one piece per GOP, and it says so (installed, finding the tools beside it)" \
  bash -c "env -u LTMC_BIN '$work/installed/ltmc-slurm-encode' '$sample' '$work/five.ltmc' --pieces 9 ${fast[*]} 2>'$work/err' && grep -q '5 pieces instead of 9' '$work/err' && '$tools/ltmc-info' '$work/five.ltmc' | grep -q 'key frames at: 0 8 16 24 32$' && [ \$('$tools/ltmc-dec' --stream '$work/five.ltmc' | wc -c) -eq \$(stat -c %s '$work/pieces.raw') ]"

# A piece that fails: frame 29 (30.obj, in the third piece) is not a mesh the reader accepts.
mkdir "$work/broken"
cp "$sample"/*.obj "$work/broken/"
printf 'v 0 0 zero\nf 1 2 3\n' > "$work/broken/30.obj"
check "a failing piece fails the recipe" \
  bash -c "! '$recipe' '$work/broken' '$work/broken.ltmc' --pieces 3 --bin '$tools' ${fast[*]} 2>'$work/err'"
check "  ... with that piece's one-line message on its last line" \
  bash -c "tail -1 '$work/err' | grep -q '^slurm-encode: piece 2 (frames 24:39) failed: ltmc-enc: .*30.obj'"
check "  ... and no output" test ! -e "$work/broken.ltmc"

# A piece whose job dies before it can write its exit status (here its script is killed, as a lost
# node or a time limit would end it): the recipe notices when the jobs have gone.
mkdir "$work/dying"
ln -s "$tools/ltmc-cat" "$work/dying/ltmc-cat"
cat > "$work/dying/ltmc-enc" <<WRAPPER
#!/usr/bin/env bash
case " \$* " in *" 24:39 "*) echo "the node went away"; kill -KILL \$PPID; exit 9 ;; esac
exec '$tools/ltmc-enc' "\$@"
WRAPPER
chmod +x "$work/dying/ltmc-enc"
check "a piece that ends without an exit status fails the recipe" \
  bash -c "! LTMC_SLURM_GRACE=1 '$recipe' '$sample' '$work/dying.ltmc' --pieces 3 --bin '$work/dying' ${fast[*]} 2>'$work/err2'"
check "  ... saying which piece, with its log's last line" \
  bash -c "tail -1 '$work/err2' | grep -q '^slurm-encode: piece 2 (frames 24:39) ended without finishing: the node went away'"
check "  ... and no output" test ! -e "$work/dying.ltmc"
cat "$work/err" "$work/err2"
echo "the Slurm test took $((SECONDS - started)) s"
finish slurm
