#!/usr/bin/env python3
"""Transport latency across two network namespaces against one host (issue #15).

    bench/split_latency.py [--duration 30] [--repeat 1] [--cases shm,udp,netns] [--build build]

Runs the small plant (launch/benchmark_wpp_ess_small.yaml) in real time, load step at 10 s:
  shm    one host, --transport shm (every node over shared memory)
  udp    one host, --transport udp (UDP over loopback)
  netns  split over two network namespaces joined by a veth pair (tests/e2e/netns_tools.py, as
         root), UDP only: grid and HPPC in one, the plants and assets in the other, two launchers
         with one --run-id, hpp_merge of the two run folders
and prints per run the load average before it, the loop overruns, the samples missed in
transport, and per link class the transport latency (wall_arrival - wall_send of every sample
delivered, summary.json latency_ms) p50/p99/max in ms. With the netns split, the classes
grid->asset, asset->grid, meter->plant, hppc->plant and plant->hppc cross the pair; the others
stay inside a namespace. Writes WORK/split_latency.json. Standard library only.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "e2e"))
import netns_tools  # noqa: E402

CROSSING = ["grid->asset", "asset->grid", "meter->plant", "hppc->plant", "plant->hppc"]


def launch(bin_dir, scenario, out, duration, extra):
    return [os.path.join(bin_dir, "hpp_launch"), scenario, "--out", out, "--no-plots", "--overwrite", "--realtime",
            "--set", f"duration_s={duration:g}", "--set", "events=[{at_s: 10, kind: load_step, pu: 0.05}]"] + extra


def one_host(bin_dir, scenario, work, duration, transport, domain):
    out = os.path.join(work, f"{transport}_{domain}")
    p = subprocess.run(launch(bin_dir, scenario, out, duration, ["--transport", transport, "--domain", str(domain)]),
                       capture_output=True, text=True)
    return out, p.returncode


def split(bin_dir, scenario, work, duration, domain):
    outs = {s: os.path.join(work, f"netns_{domain}_{s}") for s in "ab"}
    sel = {"a": "grid,hppc", "b": "WPP,SPP,ESS,wt*,pv*,es*"}
    with netns_tools.NetnsPair() as pair:
        procs = {s: subprocess.Popen(pair.wrap(s, launch(bin_dir, scenario, outs[s], duration,
                                                         ["--run-id", f"bench-{os.getpid()}-{domain}", "--nodes", sel[s],
                                                          "--transport", "udp", "--domain", str(domain)])),
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for s in "ab"}
        rcs = [procs[s].wait() for s in "ab"]
    m = subprocess.run([os.path.join(bin_dir, "hpp_merge"), "--no-plots", outs["a"], outs["b"]], capture_output=True, text=True)
    return outs["a"], max(rcs + [m.returncode])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default=os.path.join(HERE, "..", "launch", "benchmark_wpp_ess_small.yaml"))
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--cases", default="shm,udp,netns")
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build"))
    ap.add_argument("--work")
    args = ap.parse_args()
    cases = args.cases.split(",")
    if any(c not in ("shm", "udp", "netns") for c in cases) or args.duration < 12 or args.repeat < 1:
        ap.error("--cases from shm,udp,netns; --duration >= 12 (the load step is at 10 s); --repeat >= 1")
    bin_dir = os.path.abspath(os.path.join(args.build, "bin"))
    work = os.path.abspath(args.work) if args.work else tempfile.mkdtemp(prefix="hpp_splitbench_")
    os.makedirs(work, exist_ok=True)
    results = []
    domain = 228
    for i in range(args.repeat):
        for case in cases:
            load = os.getloadavg()[0]
            try:
                if case == "netns":
                    out, rc = split(bin_dir, args.scenario, work, args.duration, domain)
                else:
                    out, rc = one_host(bin_dir, args.scenario, work, args.duration, case, domain)
            except netns_tools.NetnsUnavailable as e:
                print(f"split_latency: netns skipped: {e}", file=sys.stderr)
                continue
            with open(os.path.join(out, "summary.json")) as f:
                s = json.load(f)
            r = {"case": case, "run": i, "exit": rc, "load_before": load, "complete": s.get("complete"),
                 "overruns": sum(s.get("overruns", {}).values()),
                 "missed": s.get("missed_in_transport", {}).get("total", 0), "latency": {}}
            for cls, v in sorted(s.get("latency_ms", {}).items()):
                if v.get("count", 0) > 0:
                    r["latency"][cls] = {k: v[k] for k in ("count", "transport_p50", "transport_p99", "transport_max")}
            results.append(r)
            print(f"{case} run {i}: exit {rc}, complete {r['complete']}, load average before {load:.1f}, "
                  f"overruns {r['overruns']}, missed {r['missed']}")
            for cls, v in r["latency"].items():
                mark = " (crosses the pair)" if case == "netns" and cls in CROSSING else ""
                print(f"  {cls:15s} transport p50 {v['transport_p50']:7.3f}  p99 {v['transport_p99']:8.3f}  "
                      f"max {v['transport_max']:8.3f} ms  ({v['count']} samples){mark}")
            sys.stdout.flush()
    with open(os.path.join(work, "split_latency.json"), "w") as f:
        json.dump(results, f, indent=1)
    print(f"split_latency: {work}/split_latency.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
