#!/bin/sh
# Issue 23, first lever (the key frame's qp follows the target): for each sequence, the file
# from `--target kg=K` at the issue's SSDR KG, its bpvf, the KG that ltmc-eval measures on the
# decoded frames, the key frames' share of the file (ltmc-info) and each GOP's key qp (--report).
# Usage: tests/bench/key_qp_targets.sh BIN_DIR OUT_DIR [SEQ=KG ...]
# BIN_DIR holds ltmc-enc, ltmc-dec, ltmc-eval and ltmc-info. One encode at a time, --threads 2.
set -eu
bin=$1 out=$2
shift 2
[ $# -gt 0 ] || set -- pcow=0.804 horse-gallop=0.542 elephant-gallop=0.840
data=$(/work/shared/data/unpack $(for s in "$@"; do printf '%s ' "${s%%=*}"; done) | tail -n 1)
mkdir -p "$out"
printf '| sequence | target KG | bpvf | KG %% (ltmc-eval) | key frames | key bytes | share | key qp per GOP | seconds |\n'
printf '|---|---|---|---|---|---|---|---|---|\n'
for s in "$@"; do
  seq=${s%%=*} kg=${s#*=}
  start=$(date +%s)
  "$bin/ltmc-enc" "$data/$seq" -o "$out/$seq.ltmc" --target "kg=$kg" --threads 2 --report "$out/$seq.json" -y >/dev/null 2>"$out/$seq.log"
  seconds=$(( $(date +%s) - start ))
  rm -rf "$out/$seq.dec"
  "$bin/ltmc-dec" "$out/$seq.ltmc" -o "$out/$seq.dec" >/dev/null
  "$bin/ltmc-eval" "$data/$seq" "$out/$seq.dec" --json >"$out/$seq.eval.json"
  "$bin/ltmc-info" --json "$out/$seq.ltmc" >"$out/$seq.info.json"
  python3 - "$out/$seq" "$seq" "$kg" "$seconds" <<'PY'
import json, os, sys
base, seq, kg, seconds = sys.argv[1:]
size = os.path.getsize(base + ".ltmc")
info = json.load(open(base + ".info.json"))
rep = json.load(open(base + ".json"))
kg_reached = json.load(open(base + ".eval.json"))["kg_percent"]
v, f = info["vertices"], info["frames"]
key_bytes = info["chunks"]["KEYF"]["bytes"]
qps = [g["key_qp"] for g in rep["per_gop"]]
print("| %s | %s | %.3f | %.3f | %d | %s | %s | %s | %s |" % (
    seq, kg, 8.0 * size / (v * f), kg_reached, info["chunks"]["KEYF"]["count"], key_bytes,
    "%.0f %%" % (100.0 * key_bytes / size), " ".join(map(str, qps)), seconds))
PY
done
