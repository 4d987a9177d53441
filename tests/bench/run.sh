#!/usr/bin/env bash
# The side-by-side benchmark (issue 5): ltmc-bench on crane, chickenCrossing, horse-gallop and
# pcow, LTMC over several cluster counts with GOP labels and with the paper's per-frame labels,
# per-frame Draco over several quantisations, and the paper's two baselines. Writes into OUT_DIR
# (default build/bench): NAME.json and NAME.txt per sequence, results.md, and PNG plots
# (rate–distortion per sequence, the paper's Fig. 8). Not run by ctest: it takes tens of minutes.
#
# Usage: tests/bench/run.sh [OUT_DIR]
# Environment (defaults in brackets):
#   BUILD      the build folder holding apps/ltmc-bench [build]
#   SEQUENCES  [crane chickenCrossing horse-gallop pcow]
#   CLUSTERS   LTMC cluster counts [16 32 64 128 256]
#   LABELS     LTMC label modes, gop and/or frame (the paper's) [gop frame]
#   QPS        Draco quantisations [6,7,8,10,12,14]
#   BASELINES  spectral,global, or none [spectral,global]
#   RUNS       timed runs of encoding and decoding [unset: ltmc-bench's default, encode once, decode 5 times]
#   THREADS    LTMC encoder threads [1]
#   EXTRA      more ltmc-bench arguments, e.g. "--frames 20" for a quick look []
#   REPORT_ONLY=1  only rebuild results.md and the plots from the JSON files already in OUT_DIR
set -euo pipefail

# All in one function, so bash has read the whole script before running any of it: editing the
# file during a long run cannot change what the run does.
main() {
repo=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-$repo/build/bench}
build=${BUILD:-$repo/build}
sequences=${SEQUENCES:-crane chickenCrossing horse-gallop pcow}
clusters=${CLUSTERS:-16 32 64 128 256}
labels=${LABELS:-gop frame}
qps=${QPS:-6,7,8,10,12,14}
baselines=${BASELINES:-spectral,global}
runs_args=()
[ -n "${RUNS:-}" ] && runs_args=(--runs "$RUNS")
threads=${THREADS:-1}
extra=${EXTRA:-}
unpack=${LTMC_UNPACK:-$repo/../shared/data/unpack}
bench=$build/apps/ltmc-bench
for tool in jq gnuplot awk; do
  command -v "$tool" > /dev/null || { echo "run.sh: $tool is missing (bash .ci/install-deps --bench)" >&2; exit 1; }
done
mkdir -p "$out"
out=$(cd "$out" && pwd)

if [ "${REPORT_ONLY:-0}" != 1 ]; then
  [ -x "$bench" ] || { echo "run.sh: $bench is missing (build first)" >&2; exit 1; }
  baseline_args=()
  [ "$baselines" != none ] && baseline_args=(--baseline "$baselines")
  for name in $sequences; do
    data=$("$unpack" "$name")
    echo "== $name ($(date +%T))" >&2
    # shellcheck disable=SC2086  # extra is a list of arguments
    "$bench" "$data/$name" --clusters "${clusters// /,}" --labels "${labels// /,}" --draco-qp "$qps" "${runs_args[@]}" \
      --threads "$threads" "${baseline_args[@]}" --json "$out/$name.json.partial" $extra > "$out/$name.txt.partial"
    mv "$out/$name.json.partial" "$out/$name.json"
    echo "$(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)" > "$out/$name.when"
    mv "$out/$name.txt.partial" "$out/$name.txt"
    cat "$out/$name.txt"
  done
fi

# ---- report: results.md and the plots, from the JSON files --------------------------------------
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
commit=$(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)
md=$out/results.md
{
  echo "# LTMC side by side"
  echo
  echo "Written $(date -u '+%Y-%m-%d %H:%M UTC') on $(hostname): $(nproc) cores, ${cpu:-unknown CPU}, $(uname -sr);"
  echo "commit $commit (each sequence below says when it was measured); \`tests/bench/run.sh\` with clusters \"$clusters\", labels \"$labels\", Draco qp $qps,"
  echo "baselines $baselines, ${RUNS:-5} decode and ${RUNS:-1} encode run(s) (medians), $threads encoder thread(s)${EXTRA:+, extra arguments \`$EXTRA\`}."
  echo
  echo "bpvf counts whole files (Draco: every frame's bytes). KG %, Eq. 12 (mean, in mean edge lengths), the"
  echo "area-weighted normal error and the largest vertex error (mean edge lengths) are defined in [the measures](../results.md#the-measures)."
  echo "Rates marked * are the paper's accounting (coefficients × 64 bits, key frame not counted), not files."
  echo "Decoder memory is the peak resident set of a process that only decodes. The frame rates are medians of one"
  echo "process's runs on a machine that may be shared: compare them within a table only ([speed.md](../speed.md) has ratios over"
  echo "repeated runs)."
} > "$md"

for json in "$out"/*.json; do
  [ -e "$json" ] || continue
  name=$(basename "$json" .json)
  {
    echo
    jq -r '.sequence | "## \(.input | split("/") | last) (\(.frames) frames × \(.vertices) vertices, \(.faces) faces)"' "$json"
    echo
    [ -s "$out/$name.when" ] && echo "Measured $(cat "$out/$name.when")." && echo
    echo "| method | bpvf | KG % | Eq. 12 mean | normal ° | max vertex error | encode f/s | decode f/s | decoder MiB |"
    echo "|---|---|---|---|---|---|---|---|---|"
    jq -r '.methods[] | [.label, .bpvf, (if .rate == "file" then "" else "*" end), .kg_percent, .eq12_mean,
                         .normal_error_deg, .max_vertex_error, .encode_fps, .decode_fps, .decoder_peak_mib] | @tsv' "$json" |
      awk -F'\t' 'function num(v, f) { return v == "" ? "–" : sprintf(f, v) }
        { printf "| %s | %s%s | %s | %s | %s | %s | %s | %s | %s |\n", $1, num($2, "%.3f"), $3, num($4, "%.4g"),
          num($5, "%.4g"), num($6, "%.3g"), num($7, "%.3g"), num($8, "%.1f"), num($9, "%.1f"), num($10, "%.1f") }'
    echo
    echo "Paper parity (Eq. 11: 3×3 matrices of doubles and fixed-length labels, per intermediate frame):"
    echo
    jq -r '.methods[] | select(.paper_eq11_bpvf != null) |
           "- \(.label): Eq. 11 gives \(.paper_eq11_bpvf * 100 | round / 100) bpvf (\(.paper_eq11_with_key_frames_bpvf * 100 | round / 100) with the key frames); the file is \(.bpvf * 1000 | round / 1000) bpvf (labels \(.labels_bpvf * 1000 | round / 1000), matrices \(.matrices_bpvf * 1000 | round / 1000), key frames \(.key_frames_bpvf * 1000 | round / 1000))."' "$json"
    echo
    echo "![$name: bpvf against KG]($name-rd-kg.png) ![$name: bpvf against normal error]($name-rd-normal.png)"
  } >> "$md"

  # Series for gnuplot: LTMC per label mode over K, Draco over qp, Eq. 11 accounting, baselines.
  jq -r '.methods[] | select(.labels_per_gop == 1) | [.clusters, .bpvf, .kg_percent, .normal_error_deg, .eq12_mean] | @tsv' "$json" | sort -n > "$out/$name.ltmc-gop.dat"
  jq -r '.methods[] | select(.labels_per_gop == 0) | [.clusters, .bpvf, .kg_percent, .normal_error_deg, .eq12_mean] | @tsv' "$json" | sort -n > "$out/$name.ltmc-frame.dat"
  jq -r '.methods[] | select(.labels_per_gop == 0) | [.clusters, .paper_eq11_with_key_frames_bpvf, .kg_percent, .normal_error_deg, .eq12_mean] | @tsv' "$json" | sort -n > "$out/$name.eq11.dat"
  jq -r '.methods[] | select(.qp != null) | [.qp, .bpvf, .kg_percent, .normal_error_deg, .eq12_mean] | @tsv' "$json" | sort -n > "$out/$name.draco.dat"
  jq -r '.methods[] | select(.rate == "paper accounting") | [0, .bpvf, .kg_percent, .normal_error_deg, .eq12_mean, .label] | @tsv' "$json" > "$out/$name.baselines.dat"

  plot() {  # plot COLUMN YLABEL FILE
    local series=()
    [ -s "$out/$name.ltmc-gop.dat" ] && series+=("'$name.ltmc-gop.dat' using 2:$1 with linespoints lw 2 pt 7 lc rgb '#1f77b4' title 'LTMC, labels per GOP (K = ${clusters// /, })'" "'$name.ltmc-gop.dat' using 2:$1:1 with labels offset 1.2,0.6 font ',8' tc rgb '#1f77b4' notitle")
    [ -s "$out/$name.ltmc-frame.dat" ] && series+=("'$name.ltmc-frame.dat' using 2:$1 with linespoints lw 2 pt 5 lc rgb '#2ca02c' title 'LTMC, labels per frame (paper mode)'")
    [ -s "$out/$name.eq11.dat" ] && series+=("'$name.eq11.dat' using 2:$1 with linespoints dt 2 pt 4 lc rgb '#2ca02c' title 'paper mode at its Eq. 11 rate'")
    [ -s "$out/$name.draco.dat" ] && series+=("'$name.draco.dat' using 2:$1 with linespoints lw 2 pt 9 lc rgb '#d62728' title 'Draco, every frame (qp $qps)'" "'$name.draco.dat' using 2:$1:1 with labels offset 1,0.6 font ',8' tc rgb '#d62728' notitle")
    [ -s "$out/$name.baselines.dat" ] && series+=("'$name.baselines.dat' using 2:$1:6 with labels point pt 13 lc rgb 'black' offset 0,1 notitle")
    [ ${#series[@]} -gt 0 ] || return 0
    local joined
    joined=$(IFS=,; echo "${series[*]}")
    (cd "$out" && gnuplot <<GNUPLOT
set terminal pngcairo size 900,650 font ",11"
set datafile separator "\t"
set output '$3'
set title '$name: rate against $2'
set logscale xy
set xlabel 'bits per vertex per frame'
set ylabel '$2'
set grid
set key top right
plot $joined
GNUPLOT
    )
  }
  plot 3 "KG error (%)" "$name-rd-kg.png"
  plot 4 "normal error (degrees)" "$name-rd-normal.png"
done

# The paper's Fig. 8: Eq. 12 (its Err_predict) against the number of clusters, every sequence.
fig8=()
colour=0
for json in "$out"/*.json; do
  [ -e "$json" ] || continue
  name=$(basename "$json" .json)
  colour=$((colour + 1))  # one colour per sequence: solid per-frame labels, dashed GOP labels
  [ -s "$out/$name.ltmc-frame.dat" ] && fig8+=("'$name.ltmc-frame.dat' using 1:5 with linespoints lw 2 lc $colour pt 7 title '$name, labels per frame (paper)'")
  [ -s "$out/$name.ltmc-gop.dat" ] && fig8+=("'$name.ltmc-gop.dat' using 1:5 with linespoints dt 2 lc $colour pt 6 title '$name, labels per GOP'")
done
if [ ${#fig8[@]} -gt 0 ]; then
  joined=$(IFS=,; echo "${fig8[*]}")
  (cd "$out" && gnuplot <<GNUPLOT
set terminal pngcairo size 900,650 font ",11"
set output 'fig8-eq12-vs-clusters.png'
set title 'Eq. 12 error against the number of clusters (the paper''s Fig. 8)'
set logscale x 2
set logscale y
set xlabel 'clusters K'
set ylabel 'Eq. 12, mean over frames (mean edge lengths)'
set grid
set key top right
plot $joined
GNUPLOT
  )
  {
    echo
    echo "## Error against the number of clusters (the paper's Fig. 8)"
    echo
    echo "![Eq. 12 against K](fig8-eq12-vs-clusters.png)"
  } >> "$md"
fi
echo "wrote $md" >&2
}

main "$@"
