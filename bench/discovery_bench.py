#!/usr/bin/env python3
"""discovery_bench: how long a plant takes from `hpp_launch` to its first tick, with and without
the Fast DDS discovery server (issue #15: when to use which, measured for 40 and 120 nodes).

  bench/discovery_bench.py [--scenario FILE ...] [--modes on,off] [--repeat 3] [--build build]
                           [--duration 1] [--timeout 900] [--work DIR]

For each scenario, --repeat times, it runs `hpp_launch SCENARIO --set duration_s=D
--set events=[] --discovery-server MODE --no-plots --out DIR` (no events: they would lie after the
short end) once per mode, the modes alternating within each
repetition. Per run it reads:
  start_s   wall time from starting hpp_launch to the grid's "started" log line, i.e. to START:
            every process spawned, every endpoint matched (each node waits for its readers and
            writers), every node READY. This is what the user waits for before the first tick.
  wall_s    the whole run (start, D simulated seconds in lockstep, stop, record merge).
  spread_s  first to last node "started" line (START reaching the nodes).
  cpu_s     user + system CPU of hpp_launch and everything it reaped, whole run.
It prints one row per scenario and mode: node processes, runs that reached START / runs, medians
(and ranges) of start_s, wall_s and cpu_s, the worst spread_s, and the load average when the
runs began. A run that exits non-zero is reported with its exit code and the end of its stderr, and its
run folder is kept (the others are removed).
Exit code 0 if every run exited 0, 1 otherwise, 2 on bad usage. Standard library only.
"""
import argparse
import datetime
import json
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

STARTED = re.compile(r"^\[(\d\d):(\d\d):(\d\d)\.(\d{3})\] \[\w+\] \[info\] (\S+): started, run end")


def log_times(log_dir):
    """Wall times (epoch s) of every node's "started" line, by node name."""
    out = {}
    today = datetime.date.today()
    for name in os.listdir(log_dir):
        if not name.endswith(".log"):
            continue
        with open(os.path.join(log_dir, name), errors="replace") as f:
            for line in f:
                m = STARTED.match(line)
                if m:
                    h, mi, s, ms, node = m.groups()
                    t = datetime.datetime.combine(today, datetime.time(int(h), int(mi), int(s), int(ms) * 1000))
                    out[node] = t.timestamp()
                    break
    return out


def run_once(launch, scenario, mode, duration, out_dir, timeout):
    cmd = [launch, scenario, "--set", f"duration_s={duration}", "--set", "events=[]", "--discovery-server", mode, "--no-plots",
           "--out", out_dir, "--overwrite"]
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        stdout, stderr = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        stdout, stderr = proc.communicate()
        return {"rc": "timeout", "wall_s": time.time() - t0, "stderr": stderr[-400:]}
    wall = time.time() - t0
    times = log_times(os.path.join(out_dir, "logs")) if os.path.isdir(os.path.join(out_dir, "logs")) else {}
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (ru1.ru_utime + ru1.ru_stime) - (ru0.ru_utime + ru0.ru_stime)
    res = {"rc": proc.returncode, "wall_s": wall, "cpu_s": cpu, "stderr": stderr[-400:]}
    if "grid" in times:
        res["start_s"] = times["grid"] - t0
    if times:
        res["spread_s"] = max(times.values()) - min(times.values())
    res["nodes_started"] = len(times)
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", action="append", help="scenario file (repeatable); default: the reference plant")
    ap.add_argument("--modes", default="on,off", help="comma-separated --discovery-server modes (on, off, auto)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--build", default="build")
    ap.add_argument("--duration", type=float, default=1.0, help="simulated seconds per run")
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds before a run is killed")
    ap.add_argument("--work", help="folder for the run folders and bench.json (default: a fresh /tmp folder)")
    args = ap.parse_args()
    scenarios = args.scenario or ["launch/benchmark_wpp_ess.yaml"]
    modes = [m for m in args.modes.split(",") if m]
    if args.repeat < 1 or not modes or any(m not in ("on", "off", "auto") for m in modes):
        print("discovery_bench: --repeat >= 1 and --modes from on, off, auto", file=sys.stderr)
        return 2
    launch = os.path.join(args.build, "bin", "hpp_launch")
    if not os.access(launch, os.X_OK):
        print(f"discovery_bench: {launch} not found or not executable (build first)", file=sys.stderr)
        return 2
    for s in scenarios:
        if not os.path.isfile(s):
            print(f"discovery_bench: scenario {s} not found", file=sys.stderr)
            return 2
    work = args.work or tempfile.mkdtemp(prefix="hpp_discovery_bench_")
    os.makedirs(work, exist_ok=True)
    results = {}
    ok = True
    for scenario in scenarios:
        for rep in range(args.repeat):
            for mode in modes:
                out_dir = os.path.join(work, f"{os.path.basename(scenario)}_{mode}_{rep}")
                load = os.getloadavg()[0]
                r = run_once(launch, scenario, mode, args.duration, out_dir, args.timeout)
                r["load"] = load
                results.setdefault(scenario, {}).setdefault(mode, []).append(r)
                print(f"  {os.path.basename(scenario)} --discovery-server {mode} #{rep + 1}: rc {r['rc']}, "
                      f"start {r.get('start_s', float('nan')):.1f} s, wall {r['wall_s']:.1f} s, "
                      f"{r['nodes_started']} nodes started, load {load:.1f}", flush=True)
                if r["rc"] != 0:
                    ok = False
                    print("    " + r["stderr"].strip().replace("\n", "\n    "), flush=True)
                    print(f"    run folder kept: {out_dir}", flush=True)
                else:
                    shutil.rmtree(out_dir, ignore_errors=True)
    with open(os.path.join(work, "bench.json"), "w") as f:
        json.dump(results, f, indent=1)

    def stat(values):
        if not values:
            return "-"
        return f"{statistics.median(values):.1f} ({min(values):.1f}-{max(values):.1f})"

    print(f"\n{'scenario':34} {'server':6} {'nodes':>5} {'START':>7} {'start_s':>18} {'wall_s':>18} "
          f"{'cpu_s':>18} {'spread_s':>8} {'load':>10}")
    for scenario, by_mode in results.items():
        for mode, runs in by_mode.items():
            started = [r for r in runs if "start_s" in r]
            nodes = max((r["nodes_started"] for r in runs), default=0)
            loads = [r["load"] for r in runs]
            print(f"{os.path.basename(scenario):34} {mode:6} {nodes:5} {len(started):3}/{len(runs):<3} "
                  f"{stat([r['start_s'] for r in started]):>18} {stat([r['wall_s'] for r in runs]):>18} "
                  f"{stat([r['cpu_s'] for r in runs if 'cpu_s' in r]):>18} "
                  f"{max((r.get('spread_s', 0.0) for r in runs), default=0.0):8.2f} "
                  f"{min(loads):4.1f}-{max(loads):<4.1f}")
    print(f"\nper-run figures: {os.path.join(work, 'bench.json')}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
