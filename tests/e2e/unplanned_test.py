#!/usr/bin/env python3
"""Faults nobody scripted (issue #12), on the small plant over DDS. One case per ctest entry:

  unplanned_test.py --bin BUILD/bin --launch LAUNCH_DIR --work DIR --case NAME

Cases:
  lockstep_crash    SIGKILL of an asset: the run starts again with the fault as a scenario kill,
                    completes (exit 5), and re-running the run folder reproduces the record
  lockstep_restart  the same with supervision.restart: on_crash: the node comes back 2 s later
  lockstep_freeze   SIGSTOP of an asset past the freeze grace: killed by the launcher, then as above
  realtime_crash    SIGKILL of the WPP plant controller in real time: the run goes on, its assets
                    keep running on their last reference, the run ends in bounded time (exit 5)
  realtime_restart  the same with supervision.restart: on_crash on a battery: it comes back 2 s
                    later (sim) while the run goes on, record complete
  realtime_freeze   SIGSTOP of an asset for 3 s in real time: listed as a freeze (exit 5)
  sigint_launcher   Ctrl-C to hpp_launch: every node stops at its next tick and writes its
                    statistics, the record so far is kept, exit 130, no process or /dev/shm file left
  sigterm_inprocess SIGTERM to --inprocess: partial record, exit 143
  folder_in_use     a second run into a folder in use, and a run into a used folder, exit 2
  realtime_fast     --realtime --speed 10 ends within a bound
Only the Python standard library is used.
"""
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import record_tools as rt  # noqa: E402
from record_tools import expect  # noqa: E402

SMALL = "benchmark_wpp_ess_small.yaml"
SHORT = ["--set", "duration_s=200", "--set", "events=[{at_s: 150, kind: load_step, pu: 0.05}]"]
RT_SHORT = ["--realtime", "--speed", "2", "--set", "duration_s=60",
            "--set", "events=[{at_s: 20, kind: load_step, pu: 0.05}]"]


def start(args, out, extra=(), scenario=SMALL):
    cmd = [os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, scenario), "--out", out,
           "--no-plots", "--overwrite"] + list(extra)
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def node_pid(launcher, pattern, timeout_s=90):
    """pid of the node process of this launcher whose command line matches `pattern`."""
    def pid():
        ps = subprocess.run(["pgrep", "-f", "--", f"--partition hpp-run-{launcher.pid} .*{pattern}"],
                            capture_output=True, text=True)
        return int(ps.stdout.split()[0]) if ps.stdout.strip() else None
    return rt.wait_until(pid, timeout_s, f"no node process matching {pattern!r}")


def wait_for_sim(out, sim_s, timeout_s=120):
    """Waits until the grid's progress file says the run reached `sim_s` (the run is in flow)."""
    path = os.path.join(out, "logs", "grid.progress")

    def reached():
        try:
            with open(path) as f:
                return int(f.read().strip() or -1) >= sim_s * 1e9
        except (OSError, ValueError):
            return False
    rt.wait_until(reached, timeout_s, f"the run did not reach {sim_s} s of simulated time", every_s=0.1)


def nothing_left(launcher_pid, s):
    """No process of the run is alive and no shared-memory port of its domain is left."""
    ps = subprocess.run(["pgrep", "-f", "--", f"--partition hpp-run-{launcher_pid} "], capture_output=True, text=True)
    expect(ps.stdout.strip() == "", "no node process of the run is left")
    lo = 7400 + 250 * s["domain_id"]
    left = [f for f in os.listdir("/dev/shm")
            if f.startswith("fastrtps_port") and lo <= int(f[len("fastrtps_port"):].split("_")[0]) < lo + 250]
    expect(left == [], f"no shared-memory port of the run's domain is left ({left[:4]})")


def only_fault(s, node, kind):
    faults = s.get("unplanned_faults", [])
    expect(len(faults) == 1 and faults[0]["node"] == node and faults[0]["kind"] == kind,
           f"summary.json lists one unplanned {kind} of {node}: {faults}")
    return faults[0]


def check_replay(args, out, f):
    """The resolved scenario holds the fault as a kill, and running it again gives the same record."""
    with open(os.path.join(out, "scenario.resolved.yaml")) as y:
        text = y.read()
    expect(f"kind: kill, node: {f['node']}" in text, "the fault is a kill event of scenario.resolved.yaml")
    expect(os.path.isdir(os.path.join(out, "attempts", "1", "logs")), "the crashed attempt's logs are kept")
    again = os.path.join(args.work, "replayed")
    p = subprocess.run([os.path.join(args.bin, "hpp_launch"), os.path.join(out, "scenario.resolved.yaml"),
                        "--inprocess", "--no-plots", "--overwrite", "--out", again], capture_output=True, text=True)
    expect(p.returncode == 0, f"the run folder's scenario runs again (exit {p.returncode}) {p.stderr[-300:]}")
    expect(rt.compare_records(out, again) == [], "re-running the run folder reproduces the record (wall_ aside)")


def hit(args, extra, pattern, at_sim_s, sig, resume_after_s=None, timeout_s=600):
    """Starts a run, sends `sig` to the node matching `pattern` once the run reached `at_sim_s`
    (SIGCONT `resume_after_s` later if given) and waits for the launcher: (launcher, run folder,
    its stderr, summary.json, wall seconds of the whole run)."""
    out = os.path.join(args.work, "run")
    t0 = time.time()
    p = start(args, out, extra)
    victim = node_pid(p, pattern)
    wait_for_sim(out, at_sim_s)
    os.kill(victim, sig)
    if resume_after_s is not None:
        time.sleep(resume_after_s)
        os.kill(victim, signal.SIGCONT)
    _, stderr = p.communicate(timeout=timeout_s)
    return p, out, stderr, rt.summary(out), time.time() - t0


def case_lockstep_crash(args):
    p, out, stderr, s, _ = hit(args, SHORT, "--id 1002 ", 40, signal.SIGKILL)
    expect(p.returncode == 5, f"the run completes with an unplanned fault: exit 5 (got {p.returncode}) {stderr[-300:]}")
    expect(s["complete"] and s["lost_samples"] == 0, "record complete, nothing lost")
    f = only_fault(s, "wt02", "crash")
    expect("SIGKILL" in f["how"] and 40 <= f["died_at_s"] < 200, f"named cause and death stamp ({f['died_at_s']} s)")
    expect(s["lockstep_replays"] == 1, "one lockstep replay")
    # Where it died is a tick of its schedule (20 ms), and its last sample is the tick before.
    m = [r for r in rt.read_topic(out, "asset_measurement") if r["id"] == 1002]
    expect(abs(max(r["t_s"] for r in m) + 0.02 - f["died_at_s"]) < 1e-6, "its last sample is one tick before the death")
    nothing_left(p.pid, s)
    check_replay(args, out, f)


def case_lockstep_restart(args):
    """supervision.restart: on_crash: the replay restarts the node restart_delay_s after its death."""
    extra = SHORT + ["--set", "supervision={restart: on_crash, restart_delay_s: 2}"]
    p, out, stderr, s, _ = hit(args, extra, "--id 3002 ", 40, signal.SIGKILL)
    expect(p.returncode == 5, f"exit 5 (got {p.returncode}) {stderr[-300:]}")
    f = only_fault(s, "es02", "crash")
    expect("restarted at" in f["effect"], f"the effect says it was restarted: {f['effect']}")
    expect(s["complete"] and s["lost_samples"] == 0, "record complete, nothing lost")
    kinds = [e["kind"] for e in s["process_faults_executed"] if e["node"] == "es02"]
    expect(kinds == ["kill", "restart"], f"the launcher killed and restarted es02 in the replay ({kinds})")
    m = sorted(r["t_s"] for r in rt.read_topic(out, "asset_measurement") if r["id"] == 3002)
    gap = [b for a, b in zip(m, m[1:]) if b - a > 0.03]
    # It rejoins at its first tick after the restart that the plant's schedule allows (topology.h).
    expect(len(gap) == 1 and f["died_at_s"] + 2.0 - 1e-6 <= gap[0] < f["died_at_s"] + 2.2 and m[-1] > 199.9,
           f"es02 is silent from its death until 2 s later, then runs to the end (back at {gap})")
    nothing_left(p.pid, s)
    check_replay(args, out, f)


def case_lockstep_freeze(args):
    # Stopped and never continued: the launcher must act.
    p, out, stderr, s, _ = hit(args, SHORT, "--id 1002 ", 40, signal.SIGSTOP)
    expect(p.returncode == 5, f"exit 5 (got {p.returncode}) {stderr[-300:]}")
    f = only_fault(s, "wt02", "freeze")
    expect(f["frozen_for_s"] >= 5.0, f"killed after the freeze grace ({f['frozen_for_s']:.1f} s)")
    expect(s["complete"] and s["lost_samples"] == 0, "record complete, nothing lost")
    nothing_left(p.pid, s)
    check_replay(args, out, f)


def case_realtime_crash(args):
    p, out, stderr, s, wall = hit(args, RT_SHORT, "--plant WPP", 10, signal.SIGKILL, timeout_s=300)
    expect(p.returncode == 5, f"the run completes with an unplanned fault: exit 5 (got {p.returncode}) {stderr[-300:]}")
    # 30 s of wall time at speed 2, start-up, the 3 s end grace and the stop of the stragglers.
    expect(wall < 90, f"the run ended in bounded time ({wall:.1f} s for 30 s of real time)")
    f = only_fault(s, "WPP", "crash")
    expect(10 <= f["died_at_s"] < 60 and f["detected_wall_s"] > 0, f"death at {f['died_at_s']} s detected")
    expect(s["complete"] and s["lost_samples"] == 0, "record complete against the scenario with the kill")
    # Fallback: the WPP's turbines got no reference after the death and kept running to the end.
    refs = [r for r in rt.read_topic(out, "asset_reference") if 1001 <= r["id"] <= 1003]
    meas = [r for r in rt.read_topic(out, "asset_measurement") if 1001 <= r["id"] <= 1003]
    expect(max(r["t_s"] for r in refs) < f["died_at_s"], "no WPP reference after the death")
    expect(min(max(r["t_s"] for r in meas if r["id"] == i) for i in (1001, 1002, 1003)) > 59.9,
           "the WPP's turbines ran to the end on their last reference")
    nothing_left(p.pid, s)


def case_realtime_restart(args):
    """supervision.restart: on_crash in real time: the run goes on, the node comes back 2 s later
    (sim) at its rejoin tick, and the record is complete against the crash as a kill + restart."""
    extra = RT_SHORT + ["--set", "supervision={restart: on_crash, restart_delay_s: 2}"]
    p, out, stderr, s, wall = hit(args, extra, "--id 3002 ", 10, signal.SIGKILL, timeout_s=300)
    expect(p.returncode == 5, f"the run completes with an unplanned fault: exit 5 (got {p.returncode}) {stderr[-300:]}")
    expect(wall < 90, f"the run ended in bounded time ({wall:.1f} s for 30 s of real time)")
    f = only_fault(s, "es02", "crash")
    expect("on_crash" in f["effect"], f"the effect says it was restarted: {f['effect']}")
    missed = s["missed_in_transport"]["total"]
    expect(s["complete"] and s["lost_samples"] == 0 and missed == 0,
           f"record complete against the crash as kill + restart, nothing missed in transport ({missed})")
    kinds = [e["kind"] for e in s["process_faults_executed"] if e["node"] == "es02"]
    expect(kinds == ["restart"], f"the launcher restarted es02 while the run went on ({kinds})")
    outage = [o for o in s["process_faults"] if o["node"] == "es02"]
    # Rejoin tick: restart + the longest node period (0.1 s) + one base step, on the 20 ms grid.
    expect(len(outage) == 1 and abs(outage[0]["restart_at_s"] - (f["died_at_s"] + 2.0)) < 1e-6 and
           abs(outage[0]["rejoined_at_s"] - (f["died_at_s"] + 2.12)) < 1e-6,
           f"summary.json lists the outage from the death to the rejoin tick: {outage}")
    m = sorted(r["t_s"] for r in rt.read_topic(out, "asset_measurement") if r["id"] == 3002)
    gap = [(a, b) for a, b in zip(m, m[1:]) if b - a > 0.03]
    expect(len(gap) == 1 and abs(gap[0][1] - outage[0]["rejoined_at_s"]) < 1e-6 and m[-1] > 59.9,
           f"es02 is silent from its death to its rejoin tick, then runs to the end (gap {gap})")
    nothing_left(p.pid, s)


def case_realtime_freeze(args):
    p, out, stderr, s, _ = hit(args, RT_SHORT, "--id 3001 ", 10, signal.SIGSTOP, resume_after_s=3, timeout_s=300)
    expect(p.returncode == 5, f"exit 5 (got {p.returncode}) {stderr[-300:]}")
    f = only_fault(s, "es01", "freeze")
    expect(2.0 <= f["frozen_for_s"] <= 10.0, f"the freeze lasted about 3 s ({f['frozen_for_s']:.2f} s)")
    expect(s["overruns"]["es01"] > 0, f"its late ticks show as overruns ({s['overruns']['es01']})")
    nothing_left(p.pid, s)


def case_sigint_launcher(args):
    out = os.path.join(args.work, "run")
    p = start(args, out)
    wait_for_sim(out, 30)
    p.send_signal(signal.SIGINT)
    _, stderr = p.communicate(timeout=120)
    s = rt.summary(out)
    expect(p.returncode == 130, f"exit 130 after SIGINT (got {p.returncode}) {stderr[-300:]}")
    expect(s["complete"] is False and "SIGINT" in s.get("failure", ""), f"summary says why: {s.get('failure')}")
    expect(30 <= s["sim_time_reached_s"] < 600, f"sim time reached {s['sim_time_reached_s']} s")
    f = rt.read_topic(out, "grid_frequency")
    expect(len(f) >= 30 / 0.02, f"the record keeps every grid sample up to the stop ({len(f)})")
    expect(s["stats_missing"] == [], f"every node wrote its statistics ({s['stats_missing']})")
    expect(len(s["nodes_stopped_by_signal"]) == 12, f"12 nodes stopped by the signal ({s['nodes_stopped_by_signal']})")
    nothing_left(p.pid, s)


def case_sigterm_inprocess(args):
    out = os.path.join(args.work, "run")
    p = start(args, out, ["--inprocess"], scenario="benchmark_wpp_ess.yaml")
    time.sleep(3)  # the reference plant takes 10-20 s in process
    p.send_signal(signal.SIGTERM)
    _, stderr = p.communicate(timeout=120)
    s = rt.summary(out)
    expect(p.returncode == 143, f"exit 143 after SIGTERM (got {p.returncode}) {stderr[-300:]}")
    expect(s["complete"] is False and "SIGTERM" in s.get("failure", ""), f"summary says why: {s.get('failure')}")
    reached = s["sim_time_reached_s"]
    expect(0 < reached < 600, f"stopped early, at {reached} s")
    f = rt.read_topic(out, "grid_frequency")
    expect(abs(len(f) * 0.02 - reached) < 0.05, f"the record holds the run up to the stop ({len(f)} rows)")


def case_folder_in_use(args):
    out = os.path.join(args.work, "run")
    p = start(args, out, SHORT)
    node_pid(p, "--id 1001 ")
    second = subprocess.run([os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, SMALL), "--out", out,
                             "--overwrite", "--inprocess"], capture_output=True, text=True, timeout=60)
    expect(second.returncode == 2 and "in use by another hpp_launch" in second.stderr,
           f"a second run into the folder in use exits 2: {second.stderr.strip()}")
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=120)
    third = subprocess.run([os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, SMALL), "--out", out,
                            "--inprocess"], capture_output=True, text=True, timeout=60)
    expect(third.returncode == 2 and "holds an earlier run" in third.stderr,
           f"a folder holding a run is refused without --overwrite: {third.stderr.strip()}")
    expect(rt.summary(out)["complete"] is False, "the earlier run's summary is untouched")


def case_realtime_fast(args):
    out = os.path.join(args.work, "run")
    t0 = time.time()
    p = start(args, out, ["--realtime", "--speed", "10"] + SHORT)
    _, stderr = p.communicate(timeout=300)
    wall = time.time() - t0
    s = rt.summary(out)
    # 20 s of wall time, start-up and the end grace; samples missed at 10x are counted (exit 4).
    expect(p.returncode in (0, 4), f"exit 0, or 4 with the missed samples counted (got {p.returncode}) {stderr[-300:]}")
    expect(wall < 120, f"the run ended in bounded time ({wall:.1f} s for 20 s of real time)")
    expect(s["complete"], "record complete")
    nothing_left(p.pid, s)


if __name__ == "__main__":
    rt.run_case(globals(), "unplanned_")
