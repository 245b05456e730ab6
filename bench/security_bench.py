#!/usr/bin/env python3
"""Cost of DDS Security (issue #15): the same real-time run, plain and with --secure.

    bench/security_bench.py [--scenario launch/benchmark_wpp_ess_small.yaml] [--duration 30] [--repeat 1]

Makes a keystore for the scenario (hpp_security init), then runs `hpp_launch --realtime` plain
and secured, alternated, and prints per run: wall time, CPU-s of all node processes (user +
system, from summary.json cpu_s_by_kind), loop overruns, and per link class the one-way latency
p50/p99 (delivery: transport + the wait for the receiver's next tick) and the transport latency
p50/p99 (until the transport handed the sample to the receiving process), in ms. Writes
WORK/security_bench.json. A secured run starts its nodes 1 s apart (hpp_launch), so its wall
time includes about 1 s per node more start-up. Only the Python standard library is used.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default=os.path.join(HERE, "..", "launch", "benchmark_wpp_ess_small.yaml"))
    ap.add_argument("--duration", type=float, default=30.0, help="simulated = wall seconds per run (default 30)")
    ap.add_argument("--repeat", type=int, default=1, help="runs per case, alternated (default 1)")
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build"))
    ap.add_argument("--work", help="folder for keystore and runs (default a new /tmp/hpp_secbench_*)")
    ap.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="passed on to hpp_launch (default: events=[{at_s: 10, kind: load_step, pu: 0.05}], a load "
                         "step inside the short run)")
    args = ap.parse_args()
    if args.duration <= 0 or args.repeat < 1:
        ap.error("--duration must be > 0 and --repeat >= 1")
    if not os.path.isfile(args.scenario):
        ap.error(f"--scenario {args.scenario}: no such file")
    bin_dir = os.path.abspath(os.path.join(args.build, "bin"))
    work = os.path.abspath(args.work) if args.work else tempfile.mkdtemp(prefix="hpp_secbench_")
    os.makedirs(work, exist_ok=True)
    ks = os.path.join(work, "keys")
    p = subprocess.run([os.path.join(bin_dir, "hpp_security"), "init", ks, "--scenario", args.scenario, "--overwrite"],
                       capture_output=True, text=True)
    if p.returncode != 0:
        print(f"security_bench: hpp_security failed: {p.stderr}", file=sys.stderr)
        return 2
    results = []
    for i in range(args.repeat):
        for case, extra in (("plain", []), ("secure", ["--secure", ks])):
            out = os.path.join(work, f"{case}{i}")
            cmd = [os.path.join(bin_dir, "hpp_launch"), args.scenario, "--realtime", "--set",
                   f"duration_s={args.duration}", "--out", out, "--overwrite", "--no-plots"] + extra
            for kv in args.set or ["events=[{at_s: 10, kind: load_step, pu: 0.05}]"]:
                cmd += ["--set", kv]
            t0 = time.monotonic()
            p = subprocess.run(cmd, capture_output=True, text=True)
            wall = time.monotonic() - t0
            if not os.path.isfile(os.path.join(out, "summary.json")):
                print(f"security_bench: {case} run wrote no summary (exit {p.returncode}): {p.stderr[-500:]}",
                      file=sys.stderr)
                return 3
            with open(os.path.join(out, "summary.json")) as f:
                s = json.load(f)
            results.append({"case": case, "exit": p.returncode, "wall_s": wall, "cpu_s": sum(s["cpu_s_by_kind"].values()),
                            "cpu_s_by_kind": s["cpu_s_by_kind"], "overruns": sum(s["overruns"].values()),
                            "latency_ms": s["latency_ms"], "complete": s["complete"]})
            print(f"{case}{i}: exit {p.returncode}, wall {wall:.1f} s", flush=True)
    with open(os.path.join(work, "security_bench.json"), "w") as f:
        json.dump(results, f, indent=1)
    print(f"\n{args.scenario}, {args.duration:g} s real time; work {work}")
    print(f"{'run':<8} {'exit':>4} {'wall s':>7} {'CPU-s':>7} {'overruns':>8}  CPU-s by kind")
    for i, r in enumerate(results):
        kinds = ", ".join(f"{k} {v:.2f}" for k, v in sorted(r["cpu_s_by_kind"].items()))
        print(f"{r['case']:<8} {r['exit']:>4} {r['wall_s']:>7.1f} {r['cpu_s']:>7.2f} {r['overruns']:>8}  {kinds}")
    print(f"\n{'link class':<16} " + " ".join(f"{r['case'] + ' p50/p99':>22}" for r in results)
          + "   (delivery ms; transport ms in brackets)")
    classes = sorted(set().union(*[r["latency_ms"].keys() for r in results]))
    for c in classes:
        cells = []
        for r in results:
            l = r["latency_ms"].get(c)
            cells.append(f"{l['p50']:.2f}/{l['p99']:.2f} [{l['transport_p50']:.2f}/{l['transport_p99']:.2f}]"
                         if l and l["count"] else "-")
        print(f"{c:<16} " + " ".join(f"{x:>22}" for x in cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
