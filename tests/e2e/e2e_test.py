#!/usr/bin/env python3
"""End-to-end tests of hpp_launch on the small benchmark (issue #5). One case per ctest entry:

  e2e_test.py --bin BUILD/bin --launch LAUNCH_DIR --work DIR --case NAME

Cases: inprocess_physics, strategies, multiprocess_identical, bad_input, stress, record_formats,
benchmark_operating_point, large_plant (the 120-asset plant, label long)
(a crashed node: unplanned_test.py).
Only the Python standard library is used (no numpy), so any python3 runs it.
"""
import gzip
import math
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import record_tools as rt  # noqa: E402
from record_tools import expect  # noqa: E402

EVENT_ONLY = "events=[{at_s: 150, kind: load_step, pu: 0.05}]"


def launch(args, out, extra=(), check=True, timeout=900, scenario="benchmark_wpp_ess_small.yaml"):
    cmd = [os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, scenario),
           "--out", out, "--no-plots", "--overwrite"] + list(extra)
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed with {proc.returncode}:\n{proc.stdout}\n{proc.stderr}")
    return proc


def sums_by_stamp(rows, field, keep):
    out = {}
    for r in rows:
        if keep(r["id"]):
            out[r["stamp_ns"]] = out.get(r["stamp_ns"], 0.0) + r[field]
    return out


def case_inprocess_physics(args):
    out = os.path.join(args.work, "physics")
    launch(args, out, ["--inprocess"])
    s = rt.summary(out)
    expect(s["complete"] and s["lost_samples"] == 0, "record complete, nothing lost")
    f = {r["stamp_ns"]: r["f_hz"] for r in rt.read_topic(out, "grid_frequency")}
    diag = rt.read_topic(out, "asset_diagnostics")
    ess = lambda i: i // 1000 == 3  # noqa: E731
    ffr = sums_by_stamp(diag, "p_ffr_mw", ess)
    fcr_all = sums_by_stamp(diag, "p_fcr_mw", lambda i: True)
    # FFR fires on the ESS only after f crosses 49.7 Hz, with its full reserve (0.8 MW).
    t_cross = min(t for t, v in f.items() if v < 49.7)
    t_ffr = min(t for t, v in ffr.items() if v > 1e-6)
    expect(t_cross <= t_ffr <= t_cross + 60_000_000, f"FFR starts within 60 ms of f < 49.7 Hz (crossing {t_cross * 1e-9:.2f} s)")
    expect(abs(max(ffr.values()) - 0.8) < 1e-6, f"ESS FFR reaches its 0.8 MW reserve (got {max(ffr.values()):.4f})")
    expect(max(v for t, v in sums_by_stamp(diag, "p_ffr_mw", lambda i: not ess(i)).items()) == 0.0, "no FFR outside the ESS")
    # FCR follows the droop: at 300 s (quasi-steady) sum P_FCR = R_up * (|df| - DB) / (0.5 - DB), computed
    # from the frequency each asset measured (its PLL) -> use the bus frequency 40 ms earlier.
    t300 = 300_000_000_000
    df = abs(f[t300] - 50.0)
    expected = 0.8 * (df - 0.1) / 0.4
    expect(abs(fcr_all[t300] - expected) < 0.01, f"FCR follows the droop at 300 s: {fcr_all[t300]:.4f} vs {expected:.4f} MW")
    # HPP PoC power rises by FFR + FCR within the FFR rise time (1 s) + measurement lag.
    meter = [r for r in rt.read_topic(out, "meter_sample") if r["id"] == 0]
    pre = sum(r["p_mw"] for r in meter if 145e9 <= r["stamp_ns"] < 150e9) / 250
    t_rise = t_ffr + 1_300_000_000
    post = [r["p_mw"] for r in meter if t_rise <= r["stamp_ns"] < t_rise + 200_000_000]
    gain = sum(post) / len(post) - pre
    want = 0.8 + fcr_all[max(t for t in fcr_all if t <= t_rise)]
    expect(gain > 0.85 * want, f"HPP PoC up by {gain:.3f} MW within 1.3 s of FFR start (FFR + FCR = {want:.3f} MW)")
    # FCR dies away after AGC restores 50 Hz; FRR follows P_FRR_set with its ramp.
    expect(abs(fcr_all[max(fcr_all)]) < 0.01, f"FCR back to ~0 at the end ({fcr_all[max(fcr_all)]:.4f} MW)")
    hppc = [r for r in rt.read_topic(out, "plant_diagnostics") if r["id"] == 0]
    p_frr_end = hppc[-1]["p_frr_mw"]
    ramp = 0.4 / 300.0 * (hppc[-1]["stamp_ns"] * 1e-9 - 400.0)
    expect(abs(p_frr_end - ramp) < 0.01, f"FRR ramps to P_FRR_set: {p_frr_end:.4f} MW vs {ramp:.4f} MW at the end")
    expect(s["tracking_rms_mw"] < 0.1, f"HPP tracks its reference before the event (RMS {s['tracking_rms_mw']:.3f} MW < 0.1)")
    expect(s["rise_time_s"] is not None and 1.0 < s["rise_time_s"] < 3.0, f"rise time {s['rise_time_s']} s in (1, 3) s")


def case_strategies(args):
    energy = {}
    for strategy in ("frob", "open_loop", "none"):
        out = os.path.join(args.work, "strategy_" + strategy)
        launch(args, out, ["--inprocess", "--set", "duration_s=200", "--set", EVENT_ONLY, "--set", "hpp.strategy=" + strategy])
        energy[strategy] = rt.summary(out)["response_energy_30s_mws"]
    print("response energy over 30 s [MW s]:", energy)
    expect(energy["none"] < 0.5 * energy["frob"], "strategy none counteracts: less than half the FROB response energy")
    expect(abs(energy["frob"] - energy["open_loop"]) < 0.1 * energy["open_loop"], "FROB within 10 % of open loop (#1)")


def case_multiprocess_identical(args):
    extra = ["--set", "duration_s=170", "--set", EVENT_ONLY]
    runs = []
    # mp1 on the lockstep default (SCHED_BATCH nodes), mp2 on the normal scheduler: the scheduler
    # changes only who runs when, never a result.
    for name, mode, sched in (("mp1", [], "SCHED_BATCH"), ("mp2", ["--lockstep-scheduler", "normal"], "SCHED_OTHER"),
                              ("ip", ["--inprocess"], None)):
        out = os.path.join(args.work, name)
        launch(args, out, extra + mode)
        s = rt.summary(out)
        expect(s["complete"], f"{name}: record complete")
        expect(s.get("scheduler") == sched, f"{name}: scheduler {sched} (got {s.get('scheduler')})")
        runs.append(out)
    nodes = [r["name"] for r in rt.summary(runs[0])["processes"] if r["name"] != "discovery"]
    unbatched = [n for n in nodes
                 if "scheduling: SCHED_BATCH" not in open(os.path.join(runs[0], "logs", n + ".log")).read()]
    expect(nodes and unbatched == [], f"mp1: every node of {len(nodes)} runs SCHED_BATCH (not: {unbatched})")
    expect(rt.compare_records(runs[0], runs[1]) == [], "two multi-process runs: identical records (wall_ aside)")
    expect(rt.compare_records(runs[0], runs[2]) == [], "multi-process and in-process: identical records (wall_ aside)")


def case_bad_input(args):
    bad = os.path.join(args.work, "bad.yaml")
    with open(os.path.join(args.launch, "benchmark_wpp_ess_small.yaml")) as f:
        text = f.read()
    with open(bad, "w") as f:
        f.write(text.replace("p_ref_mw: 16.8", "p_ref_mv: 16.8").replace("seed: 1", "seed: 1\nsede: 2"))
    exe = os.path.join(args.bin, "hpp_launch")
    p = subprocess.run([exe, bad, "--inprocess", "--no-plots", "--overwrite", "--out", os.path.join(args.work, "b1")], capture_output=True, text=True)
    expect(p.returncode == 2 and "bad.yaml:" in p.stderr and "hpp.p_ref_mw" in p.stderr and "'p_ref_mv' at line" in p.stderr,
           f"typo'd key refused with file:line and field: {p.stderr.strip()}")
    with open(bad, "w") as f:
        f.write(text.replace("seed: 1", "seed: 1\nsede: 2"))
    p = subprocess.run([exe, bad, "--inprocess", "--no-plots", "--overwrite", "--out", os.path.join(args.work, "b3")], capture_output=True, text=True)
    expect(p.returncode == 2 and "bad.yaml:" in p.stderr and "sede: unknown key (did you mean 'seed'?)" in p.stderr,
           f"unknown key refused with file:line and a hint: {p.stderr.strip()}")
    p = subprocess.run([exe, os.path.join(args.work, "missing.yaml")], capture_output=True, text=True)
    expect(p.returncode != 0 and "missing.yaml" in p.stderr, f"missing file refused: {p.stderr.strip()}")
    p = subprocess.run([exe, os.path.join(args.launch, "benchmark_wpp_ess_small.yaml"), "--inprocess", "--no-plots",
                        "--set", "grid.inertia_h_s=-4", "--overwrite", "--out", os.path.join(args.work, "b2")], capture_output=True, text=True)
    expect(p.returncode == 2 and "grid.inertia_h_s" in p.stderr and "> 0" in p.stderr, f"out-of-range refused: {p.stderr.strip()}")
    small = os.path.join(args.launch, "benchmark_wpp_ess_small.yaml")
    for prio, extra, message in (("99", [], "not in range 0 to 98"), ("abc", [], "not in range 0 to 98"),
                                 ("5", ["--inprocess"], "--rt-priority applies to node processes")):
        p = subprocess.run([exe, small, "--rt-priority", prio, "--no-plots", "--overwrite", "--out",
                            os.path.join(args.work, "b4")] + extra, capture_output=True, text=True)
        expect(p.returncode == 2 and message in p.stderr, f"--rt-priority {prio} {extra} refused: {p.stderr.strip()}")


def case_record_formats(args):
    """The record as hpp_launch writes it (issue #14): gzip CSV by default, plain with
    --set record.compress=false, the same decoded rows; per-topic decimation keeps ceil(n/k)
    rows per key and the run stays complete; compare_records sees a change inside a .gz; bad
    record keys exit 2 with a located error."""
    extra = ["--inprocess", "--set", "duration_s=60", "--set", "events=[{at_s: 20, kind: load_step, pu: 0.05}]"]
    gz, plain, dec = (os.path.join(args.work, n) for n in ("gz", "plain", "dec"))
    launch(args, gz, extra)
    launch(args, plain, extra + ["--set", "record.compress=false"])
    names = sorted(os.listdir(os.path.join(gz, "record")))
    expect(names and all(n.endswith(".csv.gz") for n in names), f"default record is gzip CSV ({names})")
    expect(all(n.endswith(".csv") for n in os.listdir(os.path.join(plain, "record"))), "record.compress=false: plain CSV")
    s = rt.summary(gz)
    expect(s["complete"] and s["record_files"]["format"] == "csv.gz" and s["record_files"]["decimated"] == {},
           "summary says the record is csv.gz, complete, not decimated")
    expect(rt.compare_records(gz, plain) == [], "gzip and plain records decode to the same rows (wall_ aside)")
    # compare_records reads inside the .gz: one changed digit is found.
    changed = os.path.join(args.work, "changed")
    shutil.copytree(gz, changed)
    path = os.path.join(changed, "record", "grid_frequency.csv.gz")
    with gzip.open(path, "rt", newline="") as f:
        lines = f.read().split("\n")
    cells = lines[5].split(",")
    cells[4] = repr(float(cells[4]) + 1e-9)
    lines[5] = ",".join(cells)
    with gzip.open(path, "wt", newline="") as f:
        f.write("\n".join(lines))
    diffs = rt.compare_records(gz, changed)
    expect(len(diffs) == 1 and diffs[0].startswith("grid_frequency.csv.gz: first difference at line 6"),
           f"a changed value inside a .csv.gz is reported ({diffs})")

    launch(args, dec, extra + ["--set", "record.decimate={asset_measurement: 4, meter_sample: 7}"])
    s = rt.summary(dec)
    expect(s["complete"] and s["lost_samples"] == 0, "decimated record is complete")
    expect(s["record_files"]["decimated"] == {"asset_measurement": 4, "meter_sample": 7}, "summary lists the decimated topics")
    for topic, k in (("asset_measurement", 4), ("meter_sample", 7)):
        full = rt.read_topic(gz, topic)
        thin = rt.read_topic(dec, topic)
        per_key_full, per_key_thin = {}, {}
        for r in full:
            per_key_full.setdefault(r["id"], []).append(r)
        for r in thin:
            per_key_thin.setdefault(r["id"], []).append(r)
        expect(sorted(per_key_thin) == sorted(per_key_full), f"{topic}: every key kept")
        counts = {i: (len(per_key_thin[i]), math.ceil(len(per_key_full[i]) / k)) for i in per_key_full}
        expect(all(a == b for a, b in counts.values()), f"{topic}: ceil(n/{k}) rows per key ({counts})")
        strip = lambda rows: [{c: v for c, v in r.items() if not c.startswith("wall_")} for r in rows]  # noqa: E731
        expect(strip(thin) == strip([r for r in full if r["seq"] % k == 0]), f"{topic}: the kept rows are seq % {k} == 0, unchanged")
        entry = next(t for t in s["record"] if t["topic"] == topic)
        expect(entry["decimate"] == k and entry["written"] == len(thin) and entry["received"] == len(full),
               f"{topic}: summary says decimate {k}, {len(thin)} of {len(full)} written")
    expect(len(rt.read_topic(dec, "asset_diagnostics")) == len(rt.read_topic(gz, "asset_diagnostics")),
           "an undecimated topic keeps every row")

    exe = os.path.join(args.bin, "hpp_launch")
    scenario = os.path.join(args.launch, "benchmark_wpp_ess_small.yaml")
    for setting, message in (("record.decimate={asset_measurment: 5}", "record.decimate.asset_measurment: unknown record topic"),
                             ("record.decimate={asset_measurement: 0}", "record.decimate.asset_measurement: expected an integer"),
                             ("record.compress=perhaps", "record.compress: expected true or false"),
                             ("record.level=0", "record.level: expected an integer in [1, 9]")):
        p = subprocess.run([exe, scenario, "--inprocess", "--no-plots", "--overwrite", "--set", setting,
                            "--out", os.path.join(args.work, "bad_record")], capture_output=True, text=True)
        expect(p.returncode == 2 and message in p.stderr and "benchmark_wpp_ess_small.yaml (--set record" in p.stderr,
               f"{setting}: exit 2, {p.stderr.strip()}")


def case_benchmark_operating_point(args):
    """Issue #13 item 6, what the benchmark scenarios settle (their comments): benchmark 2 on the
    reference plant (full sun) has the ESS charging before the event, as the paper's text on
    Fig. 16b says, and back at that charging power at the end; P_FRR follows the 300 s ramp, so it
    is 2/3 of P_FRR_set when the run ends at 600 s. Benchmark 1 (0.90 pu) cannot charge with this
    plant: the ESS discharges P* minus the renewables. Closed forms from the device models:
    WT 3 MW above 11.5 m/s; PV block 3 MW x G/1000 x (1 + 0.0035 (56.25 - T_cell)),
    T_cell = 25 + 25 G/800 (NOCT model, 25 C)."""
    def run(scenario, out, extra=()):
        cmd = [os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, scenario), "--out", out, "--no-plots",
               "--overwrite", "--inprocess"] + list(extra)
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
        if p.returncode != 0:
            raise AssertionError(f"{' '.join(cmd)} failed with {p.returncode}:\n{p.stdout}\n{p.stderr}")
        return [r for r in rt.read_topic(out, "meter_sample")]

    def mean(meter, plant_id, t0, t1):
        v = [r["p_mw"] for r in meter if r["id"] == plant_id and t0 <= r["t_s"] < t1]
        return sum(v) / len(v)

    def pv_block_mw(g):
        t_cell = 25.0 + 25.0 * g / 800.0
        return 3.0 * g / 1000.0 * (1.0 + 0.0035 * (56.25 - t_cell))

    out = os.path.join(args.work, "benchmark2")
    meter = run("benchmark_wpp_ess.yaml", out)
    want = 84.0 - (20 * 3.0 - 4.0) - 10 * pv_block_mw(1000.0)  # WPP derated by FCR 2 + FRR 2 MW
    pre = mean(meter, 3, 100.0, 150.0)
    expect(abs(want - -2.0) < 1e-9 and abs(pre - want) < 0.1,
           f"benchmark 2: ESS charges {-pre:.3f} MW before the event (closed form {-want:.3f} MW)")
    end = mean(meter, 3, 590.0, 600.0)
    expect(abs(end - pre) < 0.2, f"benchmark 2: ESS back at its pre-event power at the end ({end:.3f} vs {pre:.3f} MW)")
    hppc = [r for r in rt.read_topic(out, "plant_diagnostics") if r["id"] == 0]
    last = hppc[-1]
    ramp = 2.0 * (last["t_s"] - 400.0) / 300.0
    expect(abs(last["p_frr_mw"] - ramp) < 1e-6 and abs(last["p_frr_mw"] / 2.0 - 2.0 / 3.0) < 0.002,
           f"benchmark 2: P_FRR = {last['p_frr_mw']:.4f} MW at {last['t_s']:.1f} s = 2/3 of P_FRR_set (ramp {ramp:.4f})")
    out = os.path.join(args.work, "benchmark1")
    meter = run("benchmark_ess_only.yaml", out, ["--set", "duration_s=100", "--set", "events=[]"])
    want = 90.0 - 20 * 3.0 - 10 * pv_block_mw(800.0)
    got = mean(meter, 3, 60.0, 100.0)
    expect(abs(got - want) < 0.1, f"benchmark 1: ESS discharges {got:.3f} MW (closed form {want:.3f} MW): it cannot charge")


def case_stress(args):
    """The small plant over DDS while two busy loops hold both cores (a user's busy machine): the
    run completes, nothing is lost, no process aborts (Fast DDS assertions), and the record equals
    the in-process one."""
    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        extra = ["--set", "duration_s=200", "--set", EVENT_ONLY]
        out = os.path.join(args.work, "stress_mp")
        p = launch(args, out, extra, check=False, timeout=1200)
    finally:
        for b in busy:
            b.kill()
            b.wait()
    s = rt.summary(out)
    expect(p.returncode == 0, f"run under load exits 0 (got {p.returncode}): {p.stderr.strip()[-500:]}")
    expect(s["complete"] and s["lost_samples"] == 0, f"record complete, 0 lost (lost {s.get('lost_samples')})")
    expect(s.get("shutdown_aborts") == [], f"no process aborted at shutdown ({s.get('shutdown_aborts')})")
    bad = [r for r in s["processes"] if r["signal"] != 0 or r["exit_code"] != 0]
    expect(bad == [], f"every process exited 0 without a signal ({bad})")
    expect(s["deliveries"]["filtered_out"] == 0, "no process received a sample it then dropped (R-S2)")
    ip = os.path.join(args.work, "stress_ip")
    launch(args, ip, extra + ["--inprocess"])
    expect(rt.compare_records(out, ip) == [], "record under load identical to the in-process one (wall_ aside)")


def case_plant_inputs(args):
    """An asset sends its plant only the samples the plant can use (time.plant_inputs: newest, the
    default): the records equal those of every-tick sending, with zero delay and with a constant
    delay that is no multiple of the plant period, while the plant receives a fifth of the samples
    (plant period 0.1 s, asset period 0.02 s); with a random delay every tick is sent. The grid's
    meter samples (to the plants and the HPPC) and operator commands (to the HPPC) follow the same
    rule: a fifth or less of the grid ticks reach their readers, and the records stay equal."""
    base = ["--inprocess", "--set", "duration_s=170", "--set", EVENT_ONLY]
    delays = ["--set", "links.asset->plant.delay_s=0.25", "--set", "links.meter->plant.delay_s=0.07",
              "--set", "links.meter->hppc.delay_s=0.11", "--set", "links.operator->hppc.delay_s=0.13"]
    for label, link in (("nodelay", []), ("delay", delays),
                        ("jitter", ["--set", "links.asset->plant.uniform_delay_s=[0.05, 0.3]"])):
        runs = {}
        for mode in ("newest", "every_tick"):
            out = os.path.join(args.work, f"inputs_{label}_{mode}")
            launch(args, out, base + link + ["--set", f"time.plant_inputs={mode}"])
            s = rt.summary(out)
            expect(s["complete"] and s["lost_samples"] == 0, f"{label}/{mode}: complete, 0 lost")
            runs[mode] = (out, s["deliveries"]["by_topic"])
        expect(rt.compare_records(runs["newest"][0], runs["every_tick"][0]) == [],
               f"{label}: newest-only sending gives the every-tick record (wall_ aside)")
        newest = runs["newest"][1]["hpp/asset_measurement"]
        every = runs["every_tick"][1]["hpp/asset_measurement"]
        grid = runs["newest"][1]["hpp/asset_output"]
        expect(grid == every, f"{label}: the grid receives every asset tick ({grid} == {every})")
        if label == "jitter":
            expect(newest == every, f"{label}: a random delay sends every tick ({newest} == {every})")
        else:
            expect(abs(newest * 5 - every) <= 5 * 13, f"{label}: the plants receive a fifth ({newest} * 5 ~ {every})")
        for topic in ("hpp/meter_sample", "hpp/operator_command"):
            thin, full = runs["newest"][1][topic], runs["every_tick"][1][topic]
            expect(0 < thin and thin * 5 <= full + 5 * 4,
                   f"{label}: {topic} reaches its readers at their periods ({thin} * 5 <= {full})")


def case_large_plant(args):
    """The 120-asset plant over DDS (125 node processes and the discovery server on one host):
    every process finds its unicast ports and discovery completes, the run ends with 0 lost and
    no abort, and its record equals the in-process one. Before mutation_tries was raised
    (dds/qos_profiles.xml) the last ~26 processes to start had no port and the grid gave up
    after its 124 s discovery wait. Domain 177 (its participants beyond 120 use ports of 178's
    range, which no test uses either)."""
    extra = ["--set", "duration_s=20", "--set", "events=[{at_s: 5, kind: load_step, pu: 0.05}]"]
    large = "benchmark_wpp_ess_large.yaml"
    out = os.path.join(args.work, "large_mp")
    p = launch(args, out, extra + ["--domain", "177"], check=False, timeout=1500, scenario=large)
    s = rt.summary(out)
    expect(p.returncode == 0, f"120-asset plant over DDS exits 0 (got {p.returncode}): {p.stderr.strip()[-500:]}")
    nodes = [r for r in s["processes"] if r["name"] != "discovery"]  # the server is stopped with SIGTERM
    expect(len(nodes) == 125, f"125 node processes ran ({len(nodes)})")
    expect(s["complete"] and s["lost_samples"] == 0, f"record complete, 0 lost (lost {s.get('lost_samples')})")
    expect(s.get("shutdown_aborts") == [], f"no process aborted at shutdown ({s.get('shutdown_aborts')})")
    bad = [r for r in nodes if r["signal"] != 0 or r["exit_code"] != 0]
    expect(bad == [], f"every process exited 0 without a signal ({bad})")
    ip = os.path.join(args.work, "large_ip")
    launch(args, ip, extra + ["--inprocess"], scenario=large)
    expect(rt.compare_records(out, ip) == [], "120-asset record over DDS identical to the in-process one (wall_ aside)")


if __name__ == "__main__":
    rt.run_case(globals(), "")
