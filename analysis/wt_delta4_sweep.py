#!/usr/bin/python3
"""M1 robustness margin of the WPP loop against the upper bound taken for delta4 = T_cc,GSC
(issue #13 item 4; paper Figs. 18-19, delta1..delta6 of the WT converter).

Usage:
  /usr/bin/python3 analysis/wt_delta4_sweep.py HPP_ANALYZE SCENARIO OUT_DIR [--delta4 0.05,0.09,...]

For each delta4 upper bound it runs hpp_analyze on the WPP loop
  - with the paper's two systems (--delta-sets bounds): once on the default log grid and once on a
    dense band 22-26 Hz around the upper system's DC-link resonance (its damping is a few 1e-4 next
    to the boundary delta4 = delta5/delta6 = 0.1, so a log grid misses its peak); the margin is the
    smaller of the two;
  - with the whole box, 3 levels per delta (--delta-sets grid), on the default grid only (its
    resonances lie between 90 and 150 rad/s; the value is therefore optimistic);
and plots min |1 + 1/L| / |W1| in dB (no FROB and n = 3) against delta4: OUT_DIR/wt_delta4_m1.png,
with the numbers in OUT_DIR/wt_delta4_m1.csv. Needs python3-matplotlib (Debian's /usr/bin/python3).
"""

import argparse
import csv
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def m1_margins(exe, scenario, out, extra):
    cmd = [exe, scenario, "--plant", "wpp", "--orders", "0,3", "--max-order", "3", "--no-plots",
           "--delay-scan-max", "0.1", "--out", out] + extra
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()}")
    with open(os.path.join(out, "analysis.json")) as f:
        loop = json.load(f)["loops"][0]
    v = {x["label"]: x for x in loop["variants"]}
    return v["none"]["m1"]["min_margin_db"], v["n3"]["m1"]["min_margin_db"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("hpp_analyze")
    ap.add_argument("scenario")
    ap.add_argument("out_dir")
    ap.add_argument("--delta4", default="0.01,0.05,0.08,0.09,0.095,0.097,0.098,0.0985,0.099,0.0995")
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    rows = []
    for d4 in [float(x) for x in a.delta4.split(",")]:
        tmp = os.path.join(a.out_dir, "runs", f"d4_{d4}")
        base = ["--delta4-max", str(d4)]
        b_log = m1_margins(a.hpp_analyze, a.scenario, tmp + "_bounds", base + ["--delta-sets", "bounds"])
        b_band = m1_margins(a.hpp_analyze, a.scenario, tmp + "_band",
                            base + ["--delta-sets", "bounds", "--fmin", "22", "--fmax", "26", "--points", "40000"])
        box = m1_margins(a.hpp_analyze, a.scenario, tmp + "_box", base + ["--delta-sets", "grid", "--delta-levels", "3"])
        row = {"delta4_max_s": d4, "bounds_none_db": min(b_log[0], b_band[0]), "bounds_n3_db": min(b_log[1], b_band[1]),
               "box_none_db": box[0], "box_n3_db": box[1]}
        print(row)
        rows.append(row)
    with open(os.path.join(a.out_dir, "wt_delta4_m1.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    d4 = [r["delta4_max_s"] for r in rows]
    fig, ax = plt.subplots(figsize=(8, 4.8))
    ax.plot(d4, [r["bounds_n3_db"] for r in rows], "o-", color="C3", label="paper's two systems (all lower / all upper), n = 3")
    ax.plot(d4, [r["bounds_none_db"] for r in rows], "x--", color="C0", label="paper's two systems, no FROB")
    ax.plot(d4, [r["box_n3_db"] for r in rows], "s-", color="C2", label="whole box, 3 levels per delta, n = 3 (log grid)")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.axvline(0.1, color="k", lw=0.8, ls=":")
    ax.text(0.1, ax.get_ylim()[0], " delta5/delta6 = 0.1:\n DC loop undamped", va="bottom", fontsize=8)
    ax.set_xlabel("upper bound used for delta4 = T_cc,GSC [s]")
    ax.set_ylabel("M1 margin min |1 + 1/L| / |W1| [dB]")
    ax.set_title("WPP loop: parameter-uncertainty margin against the delta4 bound")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    out = os.path.join(a.out_dir, "wt_delta4_m1.png")
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
