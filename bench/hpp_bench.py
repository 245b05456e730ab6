#!/usr/bin/env python3
"""hpp_bench: wall time, real-time factor, CPU and memory of scenarios in lockstep multi-process,
in-process and real-time runs.

  bench/hpp_bench.py [--scenario FILE ...] [--cases lockstep,inprocess,realtime] [--repeat 3]
                     [--build build] [--set key=value ...] [--keep] [--stress N] [--work DIR]
                     [--timeout S]

For each scenario, --repeat times, it runs `hpp_launch SCENARIO --out DIR --no-plots` once per
case, the cases alternating within each repetition (lockstep, inprocess, realtime, lockstep, ...):
  lockstep   every node its own process over DDS (the default mode)
  inprocess  + --inprocess (all nodes in one process, lockstep)
  realtime   + --realtime (every node its own process, paced on the wall clock)
  <case>_view  the same + --view 0 (the live view, issue #14), with a client that reads the page's
             stream (/api/meta, /api/state, then /api/events to the end) as a browser would; the
             client runs in this process, so its CPU is not the run's. Compare e.g.
             --cases lockstep,lockstep_view for the view's cost.
Every --set is passed on as `--set key=value`.

While a run goes, /proc is polled every 0.2 s for all descendants of the hpp_launch process: the
last utime+stime seen per process, grouped by executable (asset_node, plant_node, hppc_node,
grid_node, hpp_launch, hpp_recorder, other), the sum of VmRSS over the live descendants (peak total
RSS) and the largest VmHWM of a single process (both at least wait4's ru_maxrss, which a short
run's polls can miss). The run's exact total CPU is the rusage that os.wait4 returns for
hpp_launch (it includes every descendant hpp_launch reaped); the per-kind split comes from the
polls, so it misses the last < 0.2 s of each process (a run that is hpp_launch alone, i.e.
in-process, gets the exact total as hpp_launch).

Per scenario it prints one row per case with medians over the successful repeats: wall time, RTF
(simulated s / wall s; the simulated time is summary.json's sim_time_reached_s if present, else
the scenario's duration), CPU seconds per simulated second (total from wait4, then by node kind
from the polls), DDS deliveries per grid tick (summary.json deliveries.per_grid_tick, if the
build writes it), peak total RSS, largest process RSS, record size, lost samples (worst run),
complete runs; for realtime also loop overruns (sum over nodes), the worst transport p99 latency
over the link classes and the HPP rise time next to the lockstep median. Then the lockstep /
inprocess wall ratio and whether the lockstep and inprocess records of each repetition are
identical (wall_ columns aside; tests/e2e/record_tools.compare_records), so a fast but different
run cannot pass as a speed-up.

A run that exits non-zero is reported (exit code, the end of its stderr, summary.json's failure)
and counted as failed; the benchmark goes on. Exit code: 0 if every run succeeded and every
compared pair of records matched, 1 otherwise, 2 on bad usage. Every per-run number goes to
WORK/bench.json (WORK: --work, default a fresh /tmp/hpp_bench_* folder). Without --keep the run
folders are deleted once measured and compared (their stdout/stderr stay in WORK/logs/).

--stress N keeps N busy-loop processes running during the runs (a busy user machine); the
output says so. Standard library only.
"""
import argparse
import json
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "e2e"))
import record_tools  # noqa: E402

CASES = ("lockstep", "inprocess", "realtime", "lockstep_view", "inprocess_view", "realtime_view")
KINDS = ("asset_node", "plant_node", "hppc_node", "grid_node", "hpp_launch", "hpp_recorder", "other")
POLL_S = 0.2
HZ = os.sysconf("SC_CLK_TCK")
PAGE = os.sysconf("SC_PAGE_SIZE")


# ---- /proc sampling ------------------------------------------------------------------------

def read_stat(pid):
    """(ppid, utime+stime in s, starttime ticks, comm) of a process, or None if it is gone."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            s = f.read()
        close = s.rindex(b")")
        fields = s[close + 2:].split()
        # fields[0] is the state (stat field 3): ppid = field 4, utime 14, stime 15, starttime 22.
        comm = s[s.index(b"(") + 1:close].decode(errors="replace")
        return int(fields[1]), (int(fields[11]) + int(fields[12])) / HZ, int(fields[19]), comm
    except (OSError, ValueError, IndexError):
        return None


def read_mem(pid):
    """(VmRSS, VmHWM) in bytes from /proc/PID/status (0 for a zombie or a vanished process)."""
    rss = hwm = 0
    try:
        with open(f"/proc/{pid}/status", "rb") as f:
            for line in f:
                if line.startswith(b"VmRSS:"):
                    rss = int(line.split()[1]) * 1024
                elif line.startswith(b"VmHWM:"):
                    hwm = int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return rss, hwm


def exe_kind(pid, comm):
    """Kind of a process: its executable's basename (comm, which exec sets; argv[0] if comm is
    not a known kind, e.g. a name longer than 15 characters)."""
    if comm in KINDS:
        return comm
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            argv0 = f.read().split(b"\0")[0].decode(errors="replace")
    except OSError:
        argv0 = ""
    name = os.path.basename(argv0)
    return name if name in KINDS else "other"


class TreeSampler:
    """Polls the process tree under one root pid."""

    def __init__(self, root):
        self.root = root
        self.procs = {}  # (pid, starttime) -> {"kind", "cpu_s", "hwm"}
        self.peak_rss = 0
        self.max_live = 0
        self.polls = 0

    def poll(self):
        stats = {}
        children = {}
        for d in os.listdir("/proc"):
            if not d.isdigit():
                continue
            st = read_stat(d)
            if st is None:
                continue
            pid = int(d)
            stats[pid] = st
            children.setdefault(st[0], []).append(pid)
        if self.root not in stats:
            return
        live = []
        todo = [self.root]
        while todo:  # breadth first over the descendants (the root included)
            pid = todo.pop()
            live.append(pid)
            todo.extend(children.get(pid, ()))
        total_rss = 0
        for pid in live:
            _, cpu, start, comm = stats[pid]
            key = (pid, start)
            p = self.procs.get(key)
            if p is None:
                p = self.procs[key] = {"pid": pid, "comm": None, "kind": "other", "cpu_s": 0.0, "hwm": 0}
            if p["comm"] != comm:  # first sight, or exec since (a fork shows its parent's name)
                p["comm"] = comm
                p["kind"] = exe_kind(pid, comm)
            p["cpu_s"] = max(p["cpu_s"], cpu)
            rss, hwm = read_mem(pid)
            p["hwm"] = max(p["hwm"], hwm, rss)
            total_rss += rss
        self.peak_rss = max(self.peak_rss, total_rss)
        self.max_live = max(self.max_live, len(live))
        self.polls += 1

    def cpu_by_kind(self):
        out = {k: 0.0 for k in KINDS}
        count = {k: 0 for k in KINDS}
        for p in self.procs.values():
            out[p["kind"]] += p["cpu_s"]
            count[p["kind"]] += 1
        return out, count

    def max_process_rss(self):
        return max((p["hwm"] for p in self.procs.values()), default=0)


# ---- one run ---------------------------------------------------------------------------------

def tail(path, n):
    try:
        with open(path, errors="replace") as f:
            return f.read().splitlines()[-n:]
    except OSError:
        return []


def dir_size(path):
    total = 0
    for root, _, files in os.walk(path):
        for name in files:
            try:
                total += os.path.getsize(os.path.join(root, name))
            except OSError:
                pass
    return total


def top_level_number(path, key):
    """A top-level `key: number` of a YAML file (no YAML parser in the standard library)."""
    try:
        with open(path) as f:
            for line in f:
                m = re.match(rf"{re.escape(key)}\s*:\s*([-+0-9.eE]+)\s*(#.*)?$", line)
                if m:
                    return float(m.group(1))
    except (OSError, ValueError):
        pass
    return None


def simulated_seconds(summary, out, scenario, sets):
    for key in ("sim_time_reached_s", "duration_s"):
        v = summary.get(key)
        if isinstance(v, (int, float)):
            return float(v), key
    v = top_level_number(os.path.join(out, "scenario.resolved.yaml"), "duration_s")
    if v is not None:
        return v, "scenario.resolved.yaml"
    for s in reversed(sets):
        k, _, val = s.partition("=")
        if k.strip() == "duration_s":
            try:
                return float(val), "--set"
            except ValueError:
                break
    v = top_level_number(scenario, "duration_s")
    if v is not None:
        return v, "scenario"
    w, r = summary.get("wall_time_s"), summary.get("real_time_factor")
    if isinstance(w, (int, float)) and isinstance(r, (int, float)):
        return w * r, "summary wall_time_s * real_time_factor"
    return 600.0, "default"


def summary_numbers(s):
    """The numbers of summary.json the table uses (None where absent)."""
    out = {}
    d = s.get("deliveries")
    out["deliveries_per_tick"] = d.get("per_grid_tick") if isinstance(d, dict) else None
    out["lost_samples"] = s.get("lost_samples")
    out["complete"] = s.get("complete")
    ov = s.get("overruns")
    out["overruns"] = sum(v for v in ov.values() if isinstance(v, (int, float))) if isinstance(ov, dict) else None
    p99 = None
    lat = s.get("latency_ms")
    if isinstance(lat, dict):
        for cls, l in lat.items():
            v = l.get("transport_p99") if isinstance(l, dict) else None
            if isinstance(v, (int, float)) and (p99 is None or v > p99[1]):
                p99 = (cls, v)
    out["transport_p99_ms"] = p99[1] if p99 else None
    out["transport_p99_class"] = p99[0] if p99 else None
    out["rise_time_s"] = s.get("rise_time_s")
    out["nadir_hz"] = s.get("nadir_hz")
    return out


def terminate(pid, done, grace_s=15.0):
    """SIGTERM, then SIGKILL after grace_s, to our own child hpp_launch (reaped by the reaper
    thread, which sets `done`)."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        if done.is_set():
            return
        try:
            os.kill(pid, sig)
        except ProcessLookupError:
            return
        if done.wait(grace_s):
            return


def view_client(stdout_path, done, stats):
    """Waits for hpp_launch's 'live view: URL' line, then reads the page's data as a browser does."""
    import urllib.request
    url = None
    while url is None and not done.is_set():
        try:
            with open(stdout_path) as f:
                m = re.search(r"live view: (http://127\.0\.0\.1:\d+/)", f.read())
                url = m.group(1) if m else None
        except OSError:
            pass
        if url is None:
            time.sleep(0.05)
    if url is None:
        stats["error"] = "no URL printed"
        return
    try:
        for path in ("api/meta", "api/state"):
            urllib.request.urlopen(url + path, timeout=30).read()
        with urllib.request.urlopen(url + "api/events", timeout=60) as r:
            for line in r:
                if line.startswith(b"data: "):
                    stats["messages"] = stats.get("messages", 0) + 1
                    stats["bytes"] = stats.get("bytes", 0) + len(line)
    except Exception as e:  # noqa: BLE001 - the server goes away at the end of the run
        stats.setdefault("end", str(e))


def run_once(hpp_launch, scenario, case, sets, out, log_prefix, timeout_s):
    cmd = [hpp_launch, scenario, "--out", out, "--no-plots", "--overwrite"]
    base = case[:-len("_view")] if case.endswith("_view") else case
    if base == "inprocess":
        cmd.append("--inprocess")
    elif base == "realtime":
        cmd.append("--realtime")
    if base != case:
        cmd += ["--view", "0"]
    for s in sets:
        cmd += ["--set", s]
    if os.path.exists(out):
        shutil.rmtree(out)
    stdout_path, stderr_path = log_prefix + ".stdout", log_prefix + ".stderr"
    self_before = os.times()
    with open(stdout_path, "wb") as so, open(stderr_path, "wb") as se:
        t0 = time.monotonic()
        p = subprocess.Popen(cmd, stdout=so, stderr=se, stdin=subprocess.DEVNULL)
        sampler = TreeSampler(p.pid)
        # A thread blocks in wait4, so the wall time ends when hpp_launch does (not at a poll).
        reaped = {}
        done = threading.Event()

        def reaper():
            reaped["r"] = os.wait4(p.pid, 0)
            reaped["t"] = time.monotonic()
            done.set()

        threading.Thread(target=reaper, daemon=True).start()
        view_stats = {}
        if base != case:
            threading.Thread(target=view_client, args=(stdout_path, done, view_stats), daemon=True).start()
        timed_out = False
        next_poll = t0
        while not done.is_set():
            sampler.poll()
            if timeout_s and time.monotonic() - t0 > timeout_s:
                timed_out = True
                terminate(p.pid, done)
                done.wait()
                break
            next_poll += POLL_S
            done.wait(max(0.0, next_poll - time.monotonic()))
        wall = reaped["t"] - t0
    _, status, ru = reaped["r"]
    code = os.waitstatus_to_exitcode(status)
    p.returncode = code  # reaped by wait4: keep Popen from trying again
    self_after = os.times()
    summary, summary_error = {}, None
    try:
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        summary_error = str(e)
    sim_s, sim_from = simulated_seconds(summary, out, scenario, sets)
    cpu, nproc = sampler.cpu_by_kind()
    cpu_total = ru.ru_utime + ru.ru_stime
    cpu_source = "polls"
    if len(sampler.procs) <= 1:  # hpp_launch alone (in-process): wait4 gives its CPU exactly
        cpu = {k: 0.0 for k in KINDS}
        root = next(iter(sampler.procs.values()), {"kind": "hpp_launch"})
        cpu[root["kind"]] = cpu_total
        cpu_source = "wait4 (single process)"
    maxrss = ru.ru_maxrss * 1024  # KiB on Linux: the largest of hpp_launch and its reaped descendants
    res = {
        "case": case,
        "command": cmd,
        "out": out,
        "exit_code": code,
        "timed_out": timed_out,
        "wall_s": wall,
        "sim_s": sim_s,
        "sim_s_from": sim_from,
        "rtf": sim_s / wall if wall > 0 else None,
        "cpu_total_s": cpu_total,
        "cpu_user_s": ru.ru_utime,
        "cpu_sys_s": ru.ru_stime,
        "wait4_maxrss_mb": maxrss / 1e6,
        "cpu_by_kind_s": cpu,
        "cpu_by_kind_source": cpu_source,
        "view_stream": view_stats if base != case else None,
        "processes_by_kind": nproc,
        "processes_seen": len(sampler.procs),
        "max_live_processes": sampler.max_live,
        "polls": sampler.polls,
        "poller_cpu_s": (self_after.user - self_before.user) + (self_after.system - self_before.system),
        # The polls can miss a short run's peak: wait4's ru_maxrss (exact, one process) is a floor.
        "peak_total_rss_mb": max(sampler.peak_rss, maxrss) / 1e6,
        "max_process_rss_mb": max(sampler.max_process_rss(), maxrss) / 1e6,
        "record_mb": dir_size(os.path.join(out, "record")) / 1e6,
        "summary_wall_time_s": summary.get("wall_time_s"),
        "stdout": stdout_path,
        "stderr": stderr_path,
    }
    res.update(summary_numbers(summary))
    res["ok"] = code == 0 and not timed_out
    if not res["ok"]:
        res["stderr_tail"] = tail(stderr_path, 20)
        res["summary_error"] = summary_error
        fail = summary.get("failure")
        if fail is None and summary.get("complete") is False:
            fail = "record incomplete"
        res["failure"] = fail
    return res


# ---- report ----------------------------------------------------------------------------------

def med(values):
    v = [x for x in values if isinstance(x, (int, float))]
    return statistics.median(v) if v else None


def fmt(v, spec=".2f", width=0):
    s = "-" if v is None else format(v, spec)
    return s.rjust(width) if width else s


def report_failure(res):
    print(f"    FAILED: exit code {res['exit_code']}" + (" (timed out, terminated)" if res["timed_out"] else ""))
    print(f"    command: {' '.join(res['command'])}")
    if res.get("failure"):
        text = str(res["failure"])
        print(f"    summary.json failure: {text[-1500:]}")
    elif res.get("summary_error"):
        print(f"    no summary.json: {res['summary_error']}")
    print(f"    last {len(res['stderr_tail'])} line(s) of stderr ({res['stderr']}):")
    for line in res["stderr_tail"]:
        print("      | " + line)


COLUMNS = [  # header, width, getter(row) -> text
    ("case", 14), ("ok", 5), ("wall s", 8), ("RTF", 7),
    ("cpu/s", 6), ("asset", 6), ("plant", 6), ("hppc", 6), ("grid", 6), ("launch", 6), ("rec", 6), ("other", 6),
    ("deliv/tick", 10), ("RSS MB", 7), ("proc MB", 7), ("rec MB", 7), ("lost", 5), ("complete", 8),
    ("overruns", 8), ("p99 ms", 7), ("rise s (lockstep)", 18),
]


def case_row(case, runs, lockstep_rise):
    good = [r for r in runs if r["ok"]]
    row = {"case": case, "runs": len(runs), "ok_runs": len(good)}
    row["wall_s"] = med(r["wall_s"] for r in good)
    row["rtf"] = med(r["rtf"] for r in good)
    def per_sim(get):
        return med(get(r) / r["sim_s"] for r in good if r["sim_s"])
    row["cpu_per_sim_s"] = per_sim(lambda r: r["cpu_total_s"])
    for k in KINDS:
        row["cpu_per_sim_s_" + k] = per_sim(lambda r, k=k: r["cpu_by_kind_s"][k])
    dl = [r["deliveries_per_tick"] for r in good]
    row["deliveries_per_tick"] = med(dl)
    row["peak_total_rss_mb"] = med(r["peak_total_rss_mb"] for r in good)
    row["max_process_rss_mb"] = med(r["max_process_rss_mb"] for r in good)
    row["record_mb"] = med(r["record_mb"] for r in good)
    lost = [r["lost_samples"] for r in runs if isinstance(r["lost_samples"], (int, float))]
    row["lost_samples_max"] = max(lost) if lost else None
    row["complete"] = sum(1 for r in runs if r["complete"] is True)
    row["overruns"] = med(r["overruns"] for r in good)
    row["transport_p99_ms"] = med(r["transport_p99_ms"] for r in good)
    row["rise_time_s"] = med(r["rise_time_s"] for r in good)
    row["lockstep_rise_time_s"] = lockstep_rise
    rt = case.startswith("realtime")
    if row["deliveries_per_tick"] is None:
        deliv = "n/a"
    else:
        deliv = fmt(row["deliveries_per_tick"], ".1f")
    rise = "-"
    if rt:
        rise = fmt(row["rise_time_s"], ".2f")
        rise += f" ({fmt(lockstep_rise, '.2f')})" if lockstep_rise is not None else " (n/a)"
    cells = [case, f"{len(good)}/{len(runs)}", fmt(row["wall_s"], ".1f"), fmt(row["rtf"], ".2f"),
             fmt(row["cpu_per_sim_s"], ".3f")]
    cells += [fmt(row["cpu_per_sim_s_" + k], ".3f") for k in KINDS]
    cells += [deliv, fmt(row["peak_total_rss_mb"], ".0f"), fmt(row["max_process_rss_mb"], ".0f"),
              fmt(row["record_mb"], ".1f"), fmt(row["lost_samples_max"], "d") if isinstance(row["lost_samples_max"], int)
              else fmt(row["lost_samples_max"], ".0f"), f"{row['complete']}/{len(runs)}",
              fmt(row["overruns"], ".0f") if rt else "-", fmt(row["transport_p99_ms"], ".3f") if rt else "-", rise]
    return row, cells


def print_table(rows_cells):
    widths = [max(w, len(h)) for h, w in COLUMNS]
    for _, cells in rows_cells:
        widths = [max(w, len(c)) for w, c in zip(widths, cells)]
    line = lambda cells: "  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(cells, widths)))
    print(line([h for h, _ in COLUMNS]))
    for _, cells in rows_cells:
        print(line(cells))


# ---- main ------------------------------------------------------------------------------------

def start_stress(n):
    procs = []
    for _ in range(n):
        procs.append(subprocess.Popen([sys.executable, "-c", "while True: pass"],
                                      stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    return procs


def stop_stress(procs):
    for p in procs:
        if p.poll() is None:
            p.kill()
    for p in procs:
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            pass


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", nargs="+", action="extend", metavar="FILE",
                    help="scenario file(s) (default launch/benchmark_wpp_ess.yaml); may be repeated")
    ap.add_argument("--cases", default=",".join(CASES),
                    help="comma-separated subset of lockstep,inprocess,realtime, run in this order (default all three)")
    ap.add_argument("--repeat", type=int, default=3, help="repetitions of every case (default 3)")
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build"), help="build folder with bin/hpp_launch")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="passed on to hpp_launch as --set")
    ap.add_argument("--keep", action="store_true", help="keep every run folder (default: delete once measured)")
    ap.add_argument("--stress", type=int, default=0, metavar="N", help="N busy-loop processes during the runs")
    ap.add_argument("--work", help="folder for run folders, logs and bench.json (default: a new /tmp/hpp_bench_*)")
    ap.add_argument("--timeout", type=float, default=0.0, metavar="S",
                    help="terminate a run after S wall seconds (default 0: no limit)")
    args = ap.parse_args()
    args.case_list = [c.strip() for c in args.cases.split(",") if c.strip()]
    bad = [c for c in args.case_list if c not in CASES]
    if bad or not args.case_list:
        ap.error(f"--cases: unknown case(s) {bad}; expected a comma-separated subset of {','.join(CASES)}")
    if len(set(args.case_list)) != len(args.case_list):
        ap.error("--cases: a case is listed twice")
    if args.repeat < 1:
        ap.error("--repeat must be at least 1")
    if args.stress < 0:
        ap.error("--stress must be >= 0")
    for s in args.set:
        if "=" not in s or s.startswith("="):
            ap.error(f"--set {s}: expected key=value")
    if not args.scenario:
        args.scenario = [os.path.join(HERE, "..", "launch", "benchmark_wpp_ess.yaml")]
    for sc in args.scenario:
        if not os.path.isfile(sc):
            ap.error(f"--scenario {sc}: no such file")
    return args


def main():
    args = parse_args()
    hpp_launch = os.path.abspath(os.path.join(args.build, "bin", "hpp_launch"))
    if not os.access(hpp_launch, os.X_OK):
        print(f"hpp_bench: {hpp_launch} not found (build first)", file=sys.stderr)
        return 2
    work = os.path.abspath(args.work) if args.work else tempfile.mkdtemp(prefix="hpp_bench_")
    os.makedirs(os.path.join(work, "logs"), exist_ok=True)
    scenarios = [os.path.abspath(s) for s in args.scenario]

    print(f"hpp_bench: {hpp_launch}")
    print(f"  cases {','.join(args.case_list)}, {args.repeat} repetition(s), alternated; sets: {args.set or 'none'}")
    print(f"  machine: {os.cpu_count()} CPU(s), load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    stress = []
    if args.stress:
        stress = start_stress(args.stress)
        print(f"  STRESS: {args.stress} busy-loop process(es) running during all runs "
              f"(pids {' '.join(str(p.pid) for p in stress)})")
    print(f"  work folder {work}", flush=True)

    bench = {"hpp_launch": hpp_launch, "cases": args.case_list, "repeat": args.repeat, "sets": args.set,
             "stress": args.stress, "cpu_count": os.cpu_count(), "poll_s": POLL_S,
             "load_average_start": os.getloadavg(), "scenarios": []}
    all_ok = True
    try:
        used = set()
        for scenario in scenarios:
            stem = os.path.splitext(os.path.basename(scenario))[0]
            name, i = stem, 1
            while name in used:
                i += 1
                name = f"{stem}-{i}"
            used.add(name)
            print(f"\nscenario {scenario}", flush=True)
            runs = {c: [] for c in args.case_list}
            pairs = []  # record comparisons lockstep vs inprocess
            for rep in range(args.repeat):
                this_rep = {}
                for case in args.case_list:
                    out = os.path.join(work, name, f"{case}-{rep + 1}")
                    log_prefix = os.path.join(work, "logs", f"{name}-{case}-{rep + 1}")
                    res = run_once(hpp_launch, scenario, case, args.set, out, log_prefix, args.timeout)
                    res["repetition"] = rep + 1
                    runs[case].append(res)
                    this_rep[case] = res
                    rtf = f"RTF {fmt(res['rtf'], '.2f')}, " if res["ok"] else ""
                    vs = res.get("view_stream")
                    view = f", view stream {vs.get('messages', 0)} messages {vs.get('bytes', 0) / 1e3:.0f} kB" if vs else ""
                    print(f"  run {rep + 1}/{args.repeat} {case:<9}: {res['wall_s']:7.1f} s wall, {rtf}"
                          f"CPU {res['cpu_total_s']:.1f} s, exit {res['exit_code']}{view}" + ("" if res["ok"] else " FAILED"),
                          flush=True)
                    if not res["ok"]:
                        all_ok = False
                        report_failure(res)
                a, b = this_rep.get("lockstep"), this_rep.get("inprocess")
                if a and b:
                    pair = {"repetition": rep + 1, "lockstep": a["out"], "inprocess": b["out"]}
                    if a["ok"] and b["ok"]:
                        try:
                            pair["diffs"] = record_tools.compare_records(a["out"], b["out"])
                        except OSError as e:
                            pair["diffs"] = [f"cannot compare: {e}"]
                        pair["identical"] = not pair["diffs"]
                        if pair["diffs"]:
                            all_ok = False
                    else:
                        pair["identical"] = None  # a run failed: not compared
                    pairs.append(pair)
                if not args.keep:
                    for res in this_rep.values():
                        shutil.rmtree(res["out"], ignore_errors=True)

            # Table.
            lockstep_rise = None
            if "lockstep" in runs:
                lockstep_rise = med(r["rise_time_s"] for r in runs["lockstep"] if r["ok"])
            rows_cells = [case_row(c, runs[c], lockstep_rise) for c in args.case_list]
            sims = sorted({round(r["sim_s"], 3) for rs in runs.values() for r in rs})
            print(f"\n{name}: {', '.join(f'{s:g}' for s in sims)} s simulated; medians over the successful runs of "
                  f"{args.repeat} repetition(s)" + (f"; STRESS {args.stress} busy loop(s)" if args.stress else ""))
            print("  cpu/s = CPU s per simulated s (total from wait4; by kind from /proc polls every 0.2 s: asset, plant, "
                  "hppc, grid, launch = hpp_launch, rec = hpp_recorder, other);")
            print("  RSS MB = peak sum of VmRSS over the live processes, proc MB = largest single VmHWM; lost = worst run; "
                  "overruns, p99 (worst link class transport p99) and rise time vs lockstep median: realtime only")
            print_table(rows_cells)
            med_ls = rows_cells[args.case_list.index("lockstep")][0]["wall_s"] if "lockstep" in runs else None
            med_ip = rows_cells[args.case_list.index("inprocess")][0]["wall_s"] if "inprocess" in runs else None
            ratio = med_ls / med_ip if med_ls and med_ip else None
            if "lockstep" in runs and "inprocess" in runs:
                print(f"multi-process / in-process wall ratio (lockstep median / inprocess median): {fmt(ratio, '.2f')}")
                compared = [p for p in pairs if p["identical"] is not None]
                differing = [p for p in compared if not p["identical"]]
                if not compared:
                    print("records lockstep vs inprocess (wall_ aside): not compared (no repetition with both runs successful)")
                    all_ok = False
                elif differing:
                    print(f"records lockstep vs inprocess (wall_ aside): DIFFERENT in {len(differing)} of {len(compared)} "
                          f"repetition(s): {differing[0]['diffs'][:3]}")
                else:
                    skipped = len(pairs) - len(compared)
                    print(f"records lockstep vs inprocess (wall_ aside): identical in {len(compared)} of {len(compared)} "
                          f"repetition(s)" + (f" ({skipped} not compared: a run failed)" if skipped else ""))
                    if skipped:
                        all_ok = False
            bench["scenarios"].append({"scenario": scenario, "name": name, "runs": runs,
                                       "rows": [rc[0] for rc in rows_cells], "record_comparisons": pairs,
                                       "lockstep_over_inprocess_wall": ratio})
    finally:
        if stress:
            stop_stress(stress)
        bench["load_average_end"] = os.getloadavg()
        with open(os.path.join(work, "bench.json"), "w") as f:
            json.dump(bench, f, indent=1)
    all_runs = [r for sc in bench["scenarios"] for rs in sc["runs"].values() for r in rs]
    poller = sum(r["poller_cpu_s"] for r in all_runs)
    measured = sum(r["cpu_total_s"] for r in all_runs)
    if measured > 0.5:
        print(f"\nthe /proc poller of this script used {poller:.1f} CPU s "
              f"({100 * poller / measured if measured else 0:.1f} % of the {measured:.1f} CPU s of the runs)")
    if args.stress:
        print(f"stress: {args.stress} busy-loop process(es) ran during all runs (stopped)")
    print(f"\nper-run numbers: {os.path.join(work, 'bench.json')}" +
          ("" if not args.keep else f"; run folders kept in {work}"))
    print("result:", "OK" if all_ok else "FAILED (a run failed or records differ)")
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
