#!/usr/bin/env python3
"""The headline table of README.md and docs/results.md, from the JSON files of tests/bench/run.sh.

For each sequence: LTMC at the defaults (K = 32, labels per GOP), the paper's setting (K = 256,
labels per frame), Draco coding every frame on its own at two qps, and how many times fewer bits
LTMC takes than Draco at the same KG and at the same normal error. "The same" reads Draco's curve
(every qp the run measured) at LTMC's error, interpolating log bpvf against log error between the
two qps around it. Each cell: bpvf / KG % / normal error °.

Usage: tests/bench/headline_table.py [--short] OUT_DIR [QP QP]
  OUT_DIR: run.sh's (default build/bench); QP QP: the Draco columns (default 7 10);
  --short: the README's table, without the paper's setting and with Draco at the second qp only.
"""
import glob
import json
import math
import os
import sys


def at_error(draco, error, key):
    """Draco's bpvf at `error` of measure `key`, on its curve in log-log; None outside it."""
    points = sorted(((m[key], m["bpvf"]) for m in draco), reverse=True)  # error falling, bpvf rising
    for (e0, b0), (e1, b1) in zip(points, points[1:]):
        if e0 >= error >= e1:
            t = (math.log(e0) - math.log(error)) / (math.log(e0) - math.log(e1))
            return math.exp(math.log(b0) + t * (math.log(b1) - math.log(b0)))
    return None


def cell(m):
    return "%.2f / %.2f / %.2f" % (m["bpvf"], m["kg_percent"], m["normal_error_deg"])


def main():
    args = sys.argv[1:]
    short = "--short" in args
    args = [a for a in args if a != "--short"]
    out = args[0] if args else "build/bench"
    qps = [int(q) for q in args[1:3]] or [7, 10]
    if short:
        qps = qps[-1:]
    print("| sequence (frames × vertices) | LTMC, defaults | " + ("" if short else "LTMC, the paper's setting | ")
          + " | ".join("Draco qp %d" % q for q in qps)
          + " | fewer bits than Draco at the same KG / normal error |")
    print("|---|---|" + ("" if short else "---|") + "---|" * len(qps) + "---|")
    for path in sorted(glob.glob(os.path.join(out, "*.json"))):
        run = json.load(open(path))
        seq = run["sequence"]
        methods = list(run["methods"].values()) if isinstance(run["methods"], dict) else run["methods"]
        draco = [m for m in methods if m.get("qp") is not None]
        ltmc = [m for m in methods if m.get("qp") is None and m.get("rate") == "file"]
        default = next((m for m in ltmc if m.get("clusters") == 32 and m.get("labels_per_gop") == 1), None)
        paper = next((m for m in ltmc if m.get("clusters") == 256 and m.get("labels_per_gop") == 0), None)
        if default is None or not draco:
            continue
        ratios = []
        for key in ("kg_percent", "normal_error_deg"):
            b = at_error(draco, default[key], key)
            ratios.append("%.1f×" % (b / default["bpvf"]) if b else "–")
        by_qp = {m["qp"]: m for m in draco}
        name = os.path.basename(seq["input"].rstrip("/"))
        columns = [cell(default)] + ([] if short else [cell(paper) if paper else "–"])
        columns += [cell(by_qp[q]) if q in by_qp else "–" for q in qps]
        print("| %s (%d × %d) | %s | %s |" % (name, seq["frames"], seq["vertices"], " | ".join(columns), " / ".join(ratios)))


if __name__ == "__main__":
    main()
