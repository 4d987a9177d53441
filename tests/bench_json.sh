#!/usr/bin/env bash
# ltmc-bench on six frames of the sample: the JSON holds every method asked for, with sane values
# (positive rates, finite errors, finer Draco quantisation gives lower error at a higher rate,
# rates that agree with the byte counts and with Eq. 11), and bad input is one line and non-zero.
# Usage: bench_json.sh LTMC_BENCH SAMPLE_DIR
set -u
bench=$1
sample=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
check() {  # check DESCRIPTION JQ_EXPRESSION: the expression must hold on the JSON
  if jq -e "$2" "$work/out.json" > /dev/null; then echo "ok   $1"; else echo "FAIL $1: $2"; failures=$((failures + 1)); fi
}

if ! "$bench" "$sample" --frames 6 --gop 3 --clusters 16 --draco-qp 6,14 --runs 1 --baseline spectral,global \
    --spectral-coefficients 30 --global-clusters 16 --json "$work/out.json" > "$work/table.txt" 2> "$work/err"; then
  echo "FAIL ltmc-bench did not run:"; cat "$work/err"; exit 1
fi
cat "$work/table.txt"
check "the sequence is described" '.sequence.frames == 6 and .sequence.vertices == 2904 and .sequence.faces == 5804'
check "every method asked for has an entry" \
  '.methods | has("ltmc-k16-gop") and has("draco-qp6") and has("draco-qp14") and has("spectral-30") and has("global-16")'
check "every entry has every measure, finite" \
  '[.methods[] | .bpvf, .kg_percent, .eq12_mean, .eq12_max, .normal_error_deg, .max_vertex_error, .encode_fps, .decode_fps | numbers] | length == 40'
check "rates and speeds are positive" '[.methods[] | .bpvf > 0 and .encode_fps > 0 and .decode_fps > 0] | all'
check "no decoded coordinate is NaN or Inf" '[.methods[] | .finite] | all'
check "Draco at qp 14 has lower KG, normal and Eq. 12 error than at qp 6" \
  '.methods["draco-qp14"] as $f | .methods["draco-qp6"] as $c | $f.kg_percent < $c.kg_percent and $f.normal_error_deg < $c.normal_error_deg and $f.eq12_mean < $c.eq12_mean'
check "  ... and costs more" '.methods["draco-qp14"].bpvf > .methods["draco-qp6"].bpvf'
check "file rates are 8 · bytes / (vertices · frames)" \
  '.sequence as $s | [.methods[] | select(.rate == "file") | ((.bpvf - 8 * .bytes / ($s.vertices * $s.frames)) | fabs) < 1e-4 * .bpvf] | all and length == 3'
check "the decoders' peak memory is measured, above the floor of a process that decodes nothing" \
  '.decoder_floor_mib as $floor | $floor > 0 and ([.methods[] | select(.rate == "file") | .decoder_peak_mib > $floor] | all)' 
check "LTMC's errors are a few percent KG, not garbage" '.methods["ltmc-k16-gop"].kg_percent < 10'
check "Eq. 11 for K = 16: (576 · 16 + 4 · faces) / vertices" \
  '((.methods["ltmc-k16-gop"].paper_eq11_bpvf - (576 * 16 + 4 * 5804) / 2904) | fabs) < 1e-4'
check "the parts of the LTMC file add up to its rate" \
  '.methods["ltmc-k16-gop"] | ((.key_frames_bpvf + .connectivity_bpvf + .labels_bpvf + .matrices_bpvf + .anchors_bpvf + .modes_bpvf + .container_bpvf - .bpvf) | fabs) < 1e-3'
check "the spectral rate is the paper accounting, 3 · 30 · 64 / vertices" \
  '.methods["spectral-30"] | .rate == "paper accounting" and ((.bpvf - 3 * 30 * 64 / 2904) | fabs) < 1e-6 * .bpvf'
if grep -q "Draco qp 14" "$work/table.txt" && grep -q "paper parity" "$work/table.txt"; then echo "ok   the table and the paper parity are printed"
else echo "FAIL the table and the paper parity are printed"; failures=$((failures + 1)); fi

one_line_failure() {  # one_line_failure DESCRIPTION ARGS...: ltmc-bench must fail with one line on stderr
  local what=$1
  shift
  if ! "$bench" "$@" > /dev/null 2> "$work/err" && [ "$(wc -l < "$work/err")" -eq 1 ]; then echo "ok   $what"
  else echo "FAIL $what"; cat "$work/err"; failures=$((failures + 1)); fi
}
one_line_failure "a missing input is one line and non-zero" "$work/no-such-folder" --draco-qp none --runs 1
one_line_failure "a bad --draco-qp is one line and non-zero" "$sample" --frames 2 --draco-qp 6,40
one_line_failure "a --json in a missing folder is one line and non-zero" "$sample" --frames 2 --json "$work/no/x.json"
if ! "$bench" "$sample" --frames 2 --baseline fourier > /dev/null 2> "$work/err" && head -1 "$work/err" | grep -q -- --baseline; then
  echo "ok   an unknown baseline fails, naming the option (CLI11's message, as the other tools)"
else echo "FAIL an unknown baseline fails, naming the option"; failures=$((failures + 1)); fi
[ "$failures" -eq 0 ]
