#!/usr/bin/env bash
# Rate–distortion of the GOP scheduler (issue 13): does `ltmc-enc --target kg=P` trace a curve at
# or below the best fixed setting? For each sequence this measures three series of bpvf against KG
# error (../shared/NOTES.md §2):
#   targets  ltmc-enc --target kg=P for each P in TARGETS (each GOP picks its own clusters, mode
#            step and mode count);
#   fixed    ltmc-enc over the grid CLUSTERS × MODES × MODE_BITS (modes 0 is run once: with no
#            modes the mode step does nothing);
#   Draco    every frame on its own (ltmc-bench --no-ltmc), which measures the same KG.
# LTMC files are measured by ltmc-eval against the original frames; bpvf counts the whole file.
# Writes into OUT_DIR (default build/bench-targets): NAME.runs.json (every LTMC run), NAME.draco.json
# (ltmc-bench's), the .dat series the plots read, NAME-targets-kg.png (log-log, bpvf on x, KG % on
# y) and targets.md: a table per sequence, and each target point against the fixed settings' front
# at the same KG. Not run by ctest: at the defaults it takes about half an hour on 2 cores.
#
# Usage: tests/bench/targets.sh [OUT_DIR]
# Environment (defaults in brackets):
#   BUILD      the build folder holding apps/ltmc-enc, ltmc-eval and ltmc-bench [build]
#   OUT        the output folder, if OUT_DIR is not given [build/bench-targets]
#   SEQUENCES  names for ../shared/data/unpack, or "sample" (tests/data/pcow-excerpt, 40 frames)
#              [sample pcow horse-gallop crane elephant-gallop]
#   TARGETS    KG targets in percent [0.2 0.25 0.35 0.5 0.7 1.0 1.5 2.0]
#   CLUSTERS   fixed settings' cluster counts [8 16 32 64 128 256]
#   MODES      fixed settings' residual mode counts [0 20 40 64]
#   MODE_BITS  fixed settings' mode coefficient steps (--mode-bits) [10, the default]
#   QPS        Draco quantisations [6,7,8,9,10,11,12,14]
#   THREADS    ltmc-enc --threads [2]
#   LTMC_UNPACK  the script that extracts the shared sequences [../shared/data/unpack]
#   REPORT_ONLY=1  only rebuild targets.md and the plots from what OUT_DIR holds
# Each LTMC run is kept as OUT_DIR/NAME/runs/KEY.run.json and not run again: an interrupted run goes on
# where it stopped, and adding a value to MODE_BITS (say) runs only the new settings.
set -euo pipefail

# All in one function, so bash has read the whole script before running any of it: editing the
# file during a long run cannot change what the run does.
main() {
repo=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-${OUT:-$repo/build/bench-targets}}
build=${BUILD:-$repo/build}
sequences=${SEQUENCES:-sample pcow horse-gallop crane elephant-gallop}
targets=${TARGETS:-0.2 0.25 0.35 0.5 0.7 1.0 1.5 2.0}
clusters=${CLUSTERS:-8 16 32 64 128 256}
modes=${MODES:-0 20 40 64}
mode_bits=${MODE_BITS:-10}
qps=${QPS:-6,7,8,9,10,11,12,14}
threads=${THREADS:-2}
unpack=${LTMC_UNPACK:-$repo/../shared/data/unpack}
enc=$build/apps/ltmc-enc
evaluate=$build/apps/ltmc-eval
bench=$build/apps/ltmc-bench
for tool in jq gnuplot awk; do
  command -v "$tool" > /dev/null || { echo "targets.sh: $tool is missing (bash .ci/install-deps --bench)" >&2; exit 1; }
done
mkdir -p "$out"
out=$(cd "$out" && pwd)
first_bits=${mode_bits%% *}

source "$repo/tests/bench/sequence_dir.sh"

# One LTMC encode and its measurement, kept as runs/KEY.run.json.
# run_ltmc DIR RUNS KEY SERIES SETTING TARGET CLUSTERS MODES MODE_BITS -- ENCODER_ARGUMENTS...
run_ltmc() {
  local dir=$1 runs=$2 key=$3 series=$4 setting=$5 target=$6 k=$7 m=$8 b=$9
  shift 10
  [ -s "$runs/$key.run.json" ] && return 0
  local file=$runs/$key.ltmc start end shape bytes reach=false
  start=$(date +%s.%N)
  "$enc" "$dir" -o "$file" -y --threads "$threads" "$@" > "$runs/$key.enc.txt" 2> "$runs/$key.enc.err" ||
    { cat "$runs/$key.enc.err" >&2; exit 1; }
  end=$(date +%s.%N)
  # "OUT: F frames, V vertices, N faces" is the encoder's first line.
  shape=$(sed -n '1s/.*: \([0-9]*\) frames, \([0-9]*\) vertices.*/\1 \2/p' "$runs/$key.enc.txt")
  [ -n "$shape" ] || { echo "targets.sh: no frame and vertex count in $runs/$key.enc.txt" >&2; exit 1; }
  # The encoder says so when some GOP cannot reach a target and took its nearest (finest) setting.
  grep -q 'out of reach' "$runs/$key.enc.err" && reach=true
  bytes=$(stat -c %s "$file")
  "$evaluate" "$dir" "$file" --json > "$runs/$key.eval.json"
  jq -c --arg series "$series" --arg setting "$setting" --arg target "$target" --arg k "$k" --arg m "$m" --arg b "$b" \
        --argjson bytes "$bytes" --argjson frames "${shape% *}" --argjson vertices "${shape#* }" \
        --argjson reach "$reach" --argjson seconds "$(awk -v s="$start" -v e="$end" 'BEGIN { print e - s }')" \
        'def num: if . == "" then null else tonumber end;
         {series: $series, setting: $setting, target_kg: ($target | num), clusters: ($k | num), modes: ($m | num),
          mode_bits: ($b | num), bytes: $bytes, frames: $frames, vertices: $vertices,
          bpvf: (8 * $bytes / ($frames * $vertices)), kg_percent, normal_error_deg, eq12_mean, max_vertex_error,
          out_of_reach: $reach, encode_seconds: $seconds}' "$runs/$key.eval.json" > "$runs/$key.run.json.partial"
  mv "$runs/$key.run.json.partial" "$runs/$key.run.json"
  rm -f "$file"  # only the figures are kept
  jq -r '"  \(.setting): \(.bpvf * 1000 | round / 1000) bpvf, KG \(.kg_percent * 1000 | round / 1000) %, \(.normal_error_deg * 100 | round / 100)°, \(.encode_seconds * 10 | round / 10) s"' "$runs/$key.run.json" >&2
}

if [ "${REPORT_ONLY:-0}" != 1 ]; then
  for tool in "$enc" "$evaluate" "$bench"; do
    [ -x "$tool" ] || { echo "targets.sh: $tool is missing (build first)" >&2; exit 1; }
  done
  for name in $sequences; do
    dir=$(sequence_dir "$repo" "$out" "$unpack" "$name")
    runs=$out/$name/runs
    mkdir -p "$runs"
    echo "== $name ($(date +%T))" >&2
    seconds=$SECONDS
    for p in $targets; do
      run_ltmc "$dir" "$runs" "target-kg$p" targets "kg=$p" "$p" "" "" "" -- --target "kg=$p"
    done
    for k in $clusters; do
      for m in $modes; do
        if [ "$m" = 0 ]; then
          run_ltmc "$dir" "$runs" "fixed-k$k-m0" fixed "K $k, modes 0" "" "$k" 0 "" -- --clusters "$k" --modes 0
        else
          for b in $mode_bits; do
            run_ltmc "$dir" "$runs" "fixed-k$k-m$m-b$b" fixed "K $k, modes $m, mode bits $b" "" "$k" "$m" "$b" -- \
              --clusters "$k" --modes "$m" --mode-bits "$b"
          done
        fi
      done
    done
    if [ ! -s "$out/$name.draco.json" ] || [ "$(jq -r '[.methods[].qp] | sort | map(tostring) | join(",")' "$out/$name.draco.json")" != \
         "$(echo "$qps" | tr ',' '\n' | sort -n | paste -sd,)" ]; then
      "$bench" "$dir" --no-ltmc --draco-qp "$qps" --runs 1 --json "$out/$name.draco.json.partial" > "$out/$name.draco.txt"
      mv "$out/$name.draco.json.partial" "$out/$name.draco.json"
    fi
    echo "$(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown), $((SECONDS - seconds)) s for the runs not yet measured (clusters \"$clusters\", modes \"$modes\", mode bits \"$mode_bits\")" >> "$out/$name.when"
  done
fi

# ---- report: targets.md and the plots, from the files in OUT_DIR ---------------------------------
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
md=$out/targets.md
{
  echo "# The GOP scheduler: --target kg=P against fixed settings and per-frame Draco"
  echo
  echo "Written $(date -u '+%Y-%m-%d %H:%M UTC') on $(nproc) cores, ${cpu:-unknown CPU}, $(uname -sr); \`tests/bench/targets.sh\` with"
  echo "targets kg = $targets; fixed settings: every run kept in the output folder (this call asked for clusters \"$clusters\""
  echo "× modes \"$modes\" × mode bits \"$mode_bits\"; runs kept from earlier calls with other lists count too: each sequence lists its own); Draco qp $qps;"
  echo "ltmc-enc --threads $threads. Errors by \`ltmc-eval\` (LTMC) and \`ltmc-bench\` (Draco, every frame on its own); bpvf = 8 × file bytes / (vertices × frames)."
  echo
  echo "\"Front\" is the fixed settings' Pareto front (no fixed point has both fewer bits and a lower KG), read at each target"
  echo "point's KG by interpolating in log bpvf against log KG between its neighbours; \"hull\" is the same on the front's lower"
  echo "convex hull in log-log, which is never above it. Excess = target bpvf / front bpvf − 1: positive means the"
  echo "target's point lies above the fixed front (more bits for the same KG). Outside the front's KG range no value is read."
  echo "The last two columns use no interpolation: the cheapest fixed setting measured whose KG is at or below the target point's."
} > "$md"

for name in $sequences; do
  runs=$out/$name/runs
  [ -d "$runs" ] || continue
  compgen -G "$runs/*.run.json" > /dev/null || continue
  jq -s 'sort_by(.series, .target_kg, .modes, .mode_bits, .clusters)' "$runs"/*.run.json > "$out/$name.runs.json"

  # The series for gnuplot and awk, tab-separated: label, bpvf, KG %, normal ° (targets: then "out of reach").
  jq -r '.[] | select(.series == "targets") | [.target_kg, .bpvf, .kg_percent, .normal_error_deg, .out_of_reach] | @tsv' "$out/$name.runs.json" |
    sort -g > "$out/$name.targets.dat"
  jq -r '.[] | select(.series == "fixed") | [.clusters, .bpvf, .kg_percent, .normal_error_deg, .modes, (.mode_bits // ""), .setting] | @tsv' \
    "$out/$name.runs.json" | sort -g > "$out/$name.fixed.dat"
  rm -f "$out/$name".fixed-m*.dat
  for m in $modes; do
    for b in $mode_bits; do
      [ "$m" = 0 ] && b=""
      awk -F'\t' -v m="$m" -v b="$b" '$5 == m && $6 == b { print $1 "\t" $2 "\t" $3 "\t" $4 }' "$out/$name.fixed.dat" \
        > "$out/$name.fixed-m$m${b:+-b$b}.dat"
      [ "$m" = 0 ] && break
    done
  done
  if [ -s "$out/$name.draco.json" ]; then
    jq -r '.methods[] | select(.qp != null) | [.qp, .bpvf, .kg_percent, .normal_error_deg] | @tsv' "$out/$name.draco.json" |
      sort -g > "$out/$name.draco.dat"
  else
    : > "$out/$name.draco.dat"
  fi

  # The fixed settings' Pareto front (bpvf rising, KG falling), then its lower convex hull in
  # log-log (monotone chain over the front, which is sorted by bpvf). Columns: bpvf, KG, setting.
  sort -t$'\t' -k2,2g -k3,3g "$out/$name.fixed.dat" |
    awk -F'\t' 'NR == 1 || $3 < best { best = $3; print $2 "\t" $3 "\t" $7 }' > "$out/$name.front.dat"
  awk -F'\t' '{ x[NR] = log($1); y[NR] = log($2); line[NR] = $0 }
    END { n = 0
      for (i = 1; i <= NR; i++) {
        while (n >= 2 && (x[h[n]] - x[h[n-1]]) * (y[i] - y[h[n-1]]) - (y[h[n]] - y[h[n-1]]) * (x[i] - x[h[n-1]]) <= 0) n--
        h[++n] = i
      }
      for (i = 1; i <= n; i++) print line[h[i]] }' "$out/$name.front.dat" > "$out/$name.hull.dat"

  # Each target point against the front and the hull at its KG: "bpvf<TAB>between" or "–".
  compare() {  # compare CURVE.dat: one line per target point: P, front bpvf at its KG, the settings either side
    awk -F'\t' 'FNR == NR { b[++n] = $1; k[n] = $2; s[n] = $3; next }
      { kg = $3; v = "–"; between = "outside the fixed points (KG " (kg > k[1] ? "above" : "below") " their range)"
        for (i = 1; i < n; i++) if (k[i] >= kg && kg >= k[i + 1]) {
          t = (log(k[i]) - log(kg)) / (log(k[i]) - log(k[i + 1]))
          v = sprintf("%.4f", exp(log(b[i]) + t * (log(b[i + 1]) - log(b[i])))); between = s[i] " … " s[i + 1]; break }
        if (n == 1 && kg == k[1]) { v = sprintf("%.4f", b[1]); between = s[1] }
        print $1 "\t" v "\t" between }' "$1" "$out/$name.targets.dat"
  }
  compare "$out/$name.front.dat" > "$out/$name.vs-front.dat"
  compare "$out/$name.hull.dat" > "$out/$name.vs-hull.dat"
  # And with no interpolation at all: the cheapest fixed point measured whose KG is no higher.
  awk -F'\t' 'FNR == NR { b[++n] = $2; k[n] = $3; s[n] = $7; next }
    { best = 0; for (i = 1; i <= n; i++) if (k[i] <= $3 && (best == 0 || b[i] < b[best])) best = i
      print best ? sprintf("%.4f\t%s (KG %.3f)", b[best], s[best], k[best]) : "–\tnone with so low a KG" }' \
    "$out/$name.fixed.dat" "$out/$name.targets.dat" > "$out/$name.vs-points.dat"
  paste "$out/$name.targets.dat" "$out/$name.vs-front.dat" "$out/$name.vs-hull.dat" "$out/$name.vs-points.dat" > "$out/$name.compare.dat"

  {
    echo
    jq -r '.[0] | "## \($name) (\(.frames) frames × \(.vertices) vertices)"' --arg name "$name" "$out/$name.runs.json"
    echo
    [ -s "$out/$name.when" ] && echo "Measured (one line per call of this script):" && echo && sed 's/^/- /' "$out/$name.when" && echo
    echo "![$name: bpvf against KG]($name-targets-kg.png)"
    echo
    echo "Target points against the fixed settings at the same KG:"
    echo
    echo "| target | bpvf | KG % | normal ° | front bpvf at this KG | excess | hull bpvf | excess | front neighbours | cheapest fixed point with no higher KG | excess |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|"
    awk -F'\t' 'function ex(t, f) { return f == "–" ? "–" : sprintf("%+.1f %%", 100 * (t / f - 1)) }
      { printf "| kg=%s%s | %.3f | %.3f | %.2f | %s | %s | %s | %s | %s | %s | %s |\n", $1, $5 == "true" ? " (out of reach)" : "", $2, $3, $4,
          $7 == "–" ? "–" : sprintf("%.3f", $7), ex($2, $7), $10 == "–" ? "–" : sprintf("%.3f", $10), ex($2, $10), $8,
          $12 == "–" ? $13 : sprintf("%.3f: %s", $12, $13), ex($2, $12) }' \
      "$out/$name.compare.dat"
    awk -F'\t' '$7 != "–" { n++; if ($2 > $7) { above++; if ($2 / $7 > worst) { worst = $2 / $7; at = $1 } } }
      END { if (n == 0) print "\nNo target point lies within the fixed points'"'"' KG range."
            else if (above == 0) print "\nAll " n " target points within the fixed points'"'"' KG range lie at or below the front."
            else printf "\n%d of %d target points within the fixed points'"'"' KG range lie above the front; the most at kg=%s, by %.1f %%.\n", above, n, at, 100 * (worst - 1) }' \
      "$out/$name.compare.dat"
    echo
    echo "Every point (out of reach: the encoder said some GOP could not meet the target and took its nearest):"
    echo
    echo "| series | setting | bpvf | KG % | normal ° |"
    echo "|---|---|---|---|---|"
    jq -r '.[] | [.series, .setting + (if .out_of_reach then " (out of reach)" else "" end), .bpvf, .kg_percent, .normal_error_deg] | @tsv' \
      "$out/$name.runs.json" | awk -F'\t' '{ printf "| %s | %s | %.3f | %.3f | %.2f |\n", $1, $2, $3, $4, $5 }'
    awk -F'\t' '{ printf "| Draco | qp %s | %.3f | %.3f | %.2f |\n", $1, $2, $3, $4 }' "$out/$name.draco.dat"
  } >> "$md"

  # The plot: the front first (a wide pale band under the rest), the fixed settings as one line
  # per mode count (colour) and mode step (dash), the targets in one colour with their P, Draco
  # with its qp. The key sits below the axes so it covers no point and leaves them the width. The axes span the LTMC
  # points (Draco's finest quantisations reach KG far below them and would squeeze the region
  # where the comparison is); Draco points beyond that are named in its key entry.
  range=$(cat "$out/$name.targets.dat" "$out/$name.fixed.dat" | awk -F'\t' '
    NR == 1 || $2 < x0 { x0 = $2 } NR == 1 || $2 > x1 { x1 = $2 } NR == 1 || $3 < y0 { y0 = $3 } NR == 1 || $3 > y1 { y1 = $3 }
    END { printf "%g %g %g %g", x0 / 1.25, x1, y0 / 1.4, y1 * 1.4 }')
  read -r x0 x1 y0 y1 <<< "$range"
  # Draco's points inside the KG range widen the x range; the rest are listed.
  x1=$(awk -F'\t' -v x1="$x1" -v y0="$y0" -v y1="$y1" '$3 >= y0 && $3 <= y1 && $2 > x1 { x1 = $2 } END { print x1 * 1.25 }' "$out/$name.draco.dat")
  beyond=$(awk -F'\t' -v y0="$y0" '$3 < y0 { s = s (s == "" ? "" : ", ") $1 } END { print s }' "$out/$name.draco.dat")
  # Targets that land on the same point (two out of reach, say) share one label.
  awk -F'\t' '{ key = $2 "\t" $3; if (!(key in label)) { order[++n] = key; label[key] = $1 } else label[key] = label[key] ", " $1 }
    END { for (i = 1; i <= n; i++) print order[i] "\t" label[order[i]] }' "$out/$name.targets.dat" > "$out/$name.target-labels.dat"
  series=("'$name.front.dat' using 1:2 with lines lw 10 lc rgb '#d4d4d4' title 'fixed settings: Pareto front'")
  colours=('#404040' '#a6761d' '#1b9e77' '#1f77b4' '#7570b3' '#e7298a' '#66a61e')
  last_modes=${modes##* }
  ci=0
  for m in $modes; do
    di=0
    for b in $mode_bits; do
      [ "$m" = 0 ] && b=""
      f=$name.fixed-m$m${b:+-b$b}.dat
      colour=${colours[ci % ${#colours[@]}]}
      if [ -s "$out/$f" ]; then
        series+=("'$f' using 2:3 with linespoints lw 1.5 dt $((di + 1)) pt $((4 + 2 * di)) ps 0.9 lc rgb '$colour' title 'fixed: modes $m${b:+, mode bits $b}'")
        # The cluster counts, on the lines of no modes and of the most modes at the first mode
        # step: every line runs through K in the same order, left to right.
        if [ "$m" = 0 ] || { [ "$m" = "$last_modes" ] && [ "$b" = "$first_bits" ]; }; then
          series+=("'$f' using 2:3:(sprintf('K %d', \$1)) with labels offset char 0,-0.9 font ',8' tc rgb '$colour' notitle")
        fi
      fi
      di=$((di + 1))
      [ "$m" = 0 ] && break
    done
    ci=$((ci + 1))
  done
  if [ -s "$out/$name.targets.dat" ]; then
    series+=("'$name.targets.dat' using 2:3 with linespoints lw 3 pt 7 ps 1.5 lc rgb '#ff7f00' title 'ltmc-enc --target kg=P (labels: P in %)'"
             "'$name.target-labels.dat' using 1:2:3 with labels offset char -1.1,0.5 right font ',10' tc rgb '#b04000' notitle")
    # A ring round the targets some GOP could not meet (it took its finest setting).
    awk -F'\t' '$5 == "true" { found = 1 } END { exit !found }' "$out/$name.targets.dat" &&
      series+=("'$name.targets.dat' using 2:(strcol(5) eq 'true' ? \$3 : NaN) with points pt 6 ps 3 lw 1.5 lc rgb '#ff7f00' title 'target out of reach (finest setting taken)'")
  fi
  [ -s "$out/$name.draco.dat" ] &&
    series+=("'$name.draco.dat' using 2:3 with linespoints lw 2 pt 9 ps 1.2 lc rgb '#d62728' title 'Draco, every frame (labels: qp)'"
             "'$name.draco.dat' using 2:3:(sprintf('qp %d', \$1)) with labels offset char 0,0.9 font ',9' tc rgb '#d62728' notitle")
  [ -n "$beyond" ] && series+=("NaN with lines lc rgb 'white' title '(Draco qp $beyond: below the chart)'")
  joined=$(IFS=,; echo "${series[*]}")
  frames_vertices=$(jq -r '.[0] | "\(.frames) frames × \(.vertices) vertices"' "$out/$name.runs.json")
  (cd "$out" && gnuplot <<GNUPLOT
set terminal pngcairo size 1500,1100 font ",11"
set datafile separator "\t"
set output '$name-targets-kg.png'
set title "$name ($frames_vertices): ltmc-enc --target kg=P against fixed settings and per-frame Draco"
set logscale xy
set xrange [$x0:$x1]
set yrange [$y0:$y1]
set xtics (0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 7, 10, 15, 20, 30, 50, 100)
set ytics (0.005, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 10, 20)
set mxtics 10
set mytics 10
set xlabel 'bits per vertex per frame (whole file)'
set ylabel 'KG error (%)'
set grid xtics ytics lc rgb '#e4e4e4'
set key outside below center horizontal Left reverse maxcols 3 font ',10' spacing 1.15 width 2
plot $joined
GNUPLOT
  )
done
echo "wrote $md" >&2
}

# exit on the same line: bash reads a script as it runs it, so a file edited during a run must not
# be read past this point either.
main "$@"; exit
