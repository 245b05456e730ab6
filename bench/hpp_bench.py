#!/usr/bin/env python3
"""hpp_bench: wall time and real-time factor of a scenario, multi-process lockstep vs in-process.

  bench/hpp_bench.py [--scenario launch/benchmark_wpp_ess.yaml] [--repeat 1] [--build build]

Runs hpp_launch (no plots) for each mode --repeat times, in alternation, and prints the median
wall time and real-time factor of each mode, their ratio, and the record sizes. The two modes
must give the same record (wall_ columns aside): that is checked too, so a fast but different
run cannot pass as a speed-up.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "e2e"))
import record_tools  # noqa: E402


def run(build, scenario, out, inprocess):
    cmd = [os.path.join(build, "bin", "hpp_launch"), scenario, "--out", out, "--no-plots"]
    if inprocess:
        cmd.append("--inprocess")
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit(f"hpp_bench: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return wall, s


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default=os.path.join(HERE, "..", "launch", "benchmark_wpp_ess.yaml"))
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build"))
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix="hpp_bench_")
    walls = {"multi-process": [], "in-process": []}
    last = {}
    for i in range(args.repeat):
        for mode in ("multi-process", "in-process"):
            out = os.path.join(work, f"{mode}-{i}")
            wall, s = run(args.build, args.scenario, out, mode == "in-process")
            walls[mode].append(wall)
            last[mode] = (out, s)
            print(f"  run {i + 1} {mode}: {wall:.1f} s wall", flush=True)
    duration = None
    for mode in walls:
        s = last[mode][1]
        duration = s["wall_time_s"] * s["real_time_factor"]
    print(f"\nscenario {os.path.basename(args.scenario)}: {duration:.0f} s simulated, "
          f"{len(last['multi-process'][1].get('processes', []))} processes in multi-process mode")
    print(f"{'mode':<15}{'median wall [s]':>17}{'RTF':>9}")
    med = {}
    for mode, w in walls.items():
        med[mode] = statistics.median(w)
        print(f"{mode:<15}{med[mode]:>17.1f}{duration / med[mode]:>9.1f}")
    print(f"in-process is {med['multi-process'] / med['in-process']:.1f}x faster "
          f"(medians of {args.repeat} run(s) each, alternated)")
    diffs = record_tools.compare_records(last["multi-process"][0], last["in-process"][0])
    print("records identical (wall_ aside):", "yes" if not diffs else f"NO: {diffs[:3]}")
    rec = os.path.join(last["multi-process"][0], "record")
    size = sum(os.path.getsize(os.path.join(rec, f)) for f in os.listdir(rec))
    print(f"record size {size / 1e6:.0f} MB, lost samples {last['multi-process'][1].get('lost_samples')}")
    print(f"run folders kept in {work}")
    return 0 if not diffs else 1


if __name__ == "__main__":
    sys.exit(main())
