#!/usr/bin/env python3
"""End-to-end fault-injection tests (issue #7) on the small plant, 60 s, load step at 20 s:

  fault_test.py --bin BUILD/bin --launch LAUNCH_DIR --work DIR --case NAME

Cases:
  kill_ess          the ESS plant controller is killed 1 s before the event (separate processes):
                    its assets still deliver FFR and FCR like the fault-free run, the run completes,
                    the record marks the outage; restarted at 40 s it takes over without a bump
  kill_hppc         the same with the HPPC
  outage            10 s outage of plant->asset during FCR: FCR unchanged, tracking recovers
  loss              30 % random loss on plant->asset: the HPP response stays with the lossless one
  determinism       one scenario with kills, restarts and link faults: two multi-process runs
                    and an in-process run give identical records
  realtime_restart  scenario kills and restarts of a turbine and of the ESS controller in real
                    time: record complete, nothing missed, rejoin at the scheduled tick, bumpless
Tolerances are stated in each check. Standard library only.
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import record_tools as rt  # noqa: E402
from record_tools import expect  # noqa: E402

STEP = "{at_s: 20, kind: load_step, pu: 0.05}"
S = 1_000_000_000


def run(args, name, events=(), extra=(), inprocess=True):
    out = os.path.join(args.work, name)
    ev = "events=[" + ", ".join((STEP,) + tuple(events)) + "]"
    cmd = [os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, "benchmark_wpp_ess_small.yaml"),
           "--out", out, "--no-plots", "--overwrite", "--set", "duration_s=60", "--set", ev] + list(extra)
    if inprocess:
        cmd.append("--inprocess")
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed with {proc.returncode}:\n{proc.stdout}\n{proc.stderr}")
    return out


def sums(run_dir, topic, field, keep):
    out = {}
    for r in rt.read_topic(run_dir, topic):
        if keep(r["id"]):
            out[r["stamp_ns"]] = out.get(r["stamp_ns"], 0.0) + r[field]
    return out


def ess(i):
    return i // 1000 == 3


def fc_delivery(run_dir, keep):
    """(FFR peak, FCR energy over 20..60 s) of the assets kept, from the ground truth."""
    ffr = sums(run_dir, "asset_diagnostics", "p_ffr_mw", keep)
    fcr = sums(run_dir, "asset_diagnostics", "p_fcr_mw", keep)
    energy = sum(v for t, v in fcr.items() if t >= 20 * S) * 0.02
    return max(ffr.values()), energy


def check_fc_like(fault, clean, keep, what):
    (ffr_f, fcr_f), (ffr_c, fcr_c) = fc_delivery(fault, keep), fc_delivery(clean, keep)
    expect(abs(ffr_f - ffr_c) <= 0.01 * ffr_c, f"{what}: FFR peak {ffr_f:.4f} MW within 1 % of the fault-free {ffr_c:.4f}")
    expect(abs(fcr_f - fcr_c) <= 0.02 * abs(fcr_c), f"{what}: FCR energy {fcr_f:.3f} MW s within 2 % of the fault-free {fcr_c:.3f}")


def hpp_power(run_dir):
    return {r["stamp_ns"]: r["p_mw"] for r in rt.read_topic(run_dir, "meter_sample") if r["id"] == 0}


def rms_diff(a, b, t0, t1):
    d = [(a[t] - b[t]) ** 2 for t in a if t0 * S <= t < t1 * S and t in b]
    return (sum(d) / len(d)) ** 0.5


def kill_case(args, node, ref_topic, keep_ref):
    clean = run(args, "clean")
    killed = run(args, "killed", [f"{{at_s: 19, kind: kill, node: {node}}}"], inprocess=False)
    s = rt.summary(killed)
    expect(s["complete"] and s["lost_samples"] == 0, f"{node} killed: the run completes, record complete")
    expect(s["process_faults"] == [{"node": node, "killed_at_s": 19.0, "restart_at_s": None}],
           f"summary.json marks the outage: {s['process_faults']}")
    refs = sums(killed, ref_topic, "p_ref_mw", keep_ref)
    expect(max(refs) < 19 * S, f"no {ref_topic} sample from the dead {node} after 19 s (last at {max(refs) / S:.1f} s)")
    check_fc_like(killed, clean, ess, f"{node} killed: ESS assets")
    check_fc_like(killed, clean, lambda i: True, f"{node} killed: all assets")

    back = run(args, "restarted", [f"{{at_s: 19, kind: kill, node: {node}}}", f"{{at_s: 40, kind: restart, node: {node}}}"],
               inprocess=False)
    s = rt.summary(back)
    expect(s["complete"] and s["process_faults"][0]["rejoined_at_s"] > 40.0, f"restarted: complete, {s['process_faults']}")
    refs = sums(back, ref_topic, "p_ref_mw", keep_ref)
    before = max(t for t in refs if t < 19 * S)
    after = min(t for t in refs if t >= 40 * S)
    bump = abs(refs[after] - refs[before])
    # Bound: 0.01 MW (0.05 % of the 20 MW HPP): what the dead controller's assets held is what
    # the new one commands first.
    expect(bump <= 0.01, f"bumpless restart: first command at {after / S:.1f} s differs by {bump:.2e} MW from the held one")
    check_fc_like(back, clean, ess, f"{node} killed and restarted: ESS assets")


def case_kill_ess(args):
    kill_case(args, "ess", "asset_reference", ess)


def case_kill_hppc(args):
    kill_case(args, "hppc", "plant_reference", lambda i: True)


def case_outage(args):
    clean = run(args, "clean")
    out = run(args, "outage", ["{at_s: 25, kind: link_outage, link: plant->asset, until_s: 35}"])
    expect(rt.summary(out)["complete"], "outage run complete")
    check_fc_like(out, clean, lambda i: True, "plant->asset outage 25..35 s: assets")
    a, b = hpp_power(out), hpp_power(clean)
    during, after = rms_diff(a, b, 25, 35), rms_diff(a, b, 50, 60)
    # Bound during the outage, from the fault-free run: the two runs are identical up to 25 s and
    # the assets' FC is the same (checked above), so the PoC difference is the difference of the
    # setpoints (held at the last one delivered before 25 s against the ones the fault-free plants
    # send) passed through the asset and meter dynamics. Those are lags with DC gain 1 and no
    # overshoot (impulse response >= 0 of area 1), and by Young's inequality such a filter does
    # not raise the RMS of a signal that starts at 0: rms(PoC difference) <= rms(setpoint change).
    sent = sums(clean, "asset_reference", "p_ref_mw", lambda i: True)
    held = sent[max(t for t in sent if t < 25 * S)]
    change = [(v - held) ** 2 for t, v in sent.items() if 25 * S <= t < 35 * S]
    bound = (sum(change) / len(change)) ** 0.5
    print(f"HPP power vs fault-free: rms {during:.4f} MW during (bound {bound:.4f}), {after:.4f} MW in 50..60 s")
    expect(during <= bound, f"during the outage: rms difference {during:.4f} MW <= {bound:.4f} MW, the rms of the "
                            "fault-free setpoint change the assets missed")
    expect(during > 10 * after, f"the outage shows while it lasts ({during:.4f} MW) and is gone after ({after:.4f} MW)")
    expect(after < 0.05, f"tracking recovers after the outage: rms difference {after:.4f} MW < 0.05 MW in 50..60 s")


def case_loss(args):
    long_run = ["--set", "duration_s=120"]  # the stability verdict needs 40 s after the event
    clean = run(args, "clean", extra=long_run)
    lossy = run(args, "lossy", extra=long_run + ["--set", "links.plant->asset.loss=0.3"])
    s, c = rt.summary(lossy), rt.summary(clean)
    expect(s["complete"], "lossy run complete (the record is what was sent)")
    e_l, e_c = s["response_energy_30s_mws"], c["response_energy_30s_mws"]
    expect(abs(e_l - e_c) <= 0.05 * e_c, f"30 s response energy {e_l:.2f} MW s within 5 % of the lossless {e_c:.2f}")
    d = rms_diff(hpp_power(lossy), hpp_power(clean), 20, 60)
    expect(d < 0.05 * c["response_peak_mw"], f"HPP power rms difference {d:.4f} MW < 5 % of the response peak")
    verdict = s["stability"]["HPP"]["verdict"]
    expect(verdict in ("stable", "oscillating") and verdict == c["stability"]["HPP"]["verdict"],
           f"stability verdict of the HPP with loss: {verdict} (lossless: {c['stability']['HPP']['verdict']})")


def case_determinism(args):
    events = ["{at_s: 19, kind: kill, node: ess}", "{at_s: 40, kind: restart, node: ess}",
              "{at_s: 30, kind: kill, node: wt01}", "{at_s: 45, kind: restart, node: wt01}",
              "{at_s: 22, kind: link_loss, link: plant->asset, loss: 0.3, until_s: 32}",
              "{at_s: 33, kind: link_delay, link: hppc->plant, uniform_delay_s: [0, 0.5], until_s: 50}"]
    runs = [run(args, "mp1", events, inprocess=False), run(args, "mp2", events, inprocess=False),
            run(args, "ip", events)]
    for r in runs:
        expect(rt.summary(r)["complete"], f"{os.path.basename(r)}: record complete")
    expect(rt.compare_records(runs[0], runs[1]) == [], "two multi-process runs with faults: identical records")
    expect(rt.compare_records(runs[0], runs[2]) == [], "multi-process and in-process with faults: identical records")


def case_realtime_restart(args):
    """Scenario kills and restarts in real time: the ESS plant controller (19 s -> 30 s) and the
    turbine wt02 (12 s -> 26 s), 45 s of wall clock."""
    events = ["{at_s: 12, kind: kill, node: wt02}", "{at_s: 26, kind: restart, node: wt02}",
              "{at_s: 19, kind: kill, node: ess}", "{at_s: 30, kind: restart, node: ess}"]
    out = run(args, "realtime_restart", events, extra=["--realtime", "--set", "duration_s=45"], inprocess=False)
    s = rt.summary(out)
    missed = s["missed_in_transport"]["total"]
    expect(s["complete"] and s["lost_samples"] == 0 and missed == 0,
           f"real time with restarts: record complete, lost {s['lost_samples']}, missed in transport {missed}")
    faults = {f["node"]: f for f in s["process_faults"]}
    # Rejoin ticks of the fault schedule: restart + longest node period (0.1 s) + base step, on
    # the node's own tick grid (ESS 0.1 s, wt02 0.02 s).
    expect(abs(faults["ess"]["rejoined_at_s"] - 30.2) < 1e-9 and abs(faults["wt02"]["rejoined_at_s"] - 26.12) < 1e-9,
           f"summary.json lists both outages with their rejoin ticks: {s['process_faults']}")
    kinds = sorted((f["node"].lower(), f["kind"]) for f in s["process_faults_executed"])
    expect(kinds == [("ess", "kill"), ("ess", "restart"), ("wt02", "kill"), ("wt02", "restart")],
           f"the launcher executed both kills and both restarts: {kinds}")
    # The restarted turbine's samples: none while it is dead, then from its rejoin tick on, with
    # seq numbers that go on along its tick grid (seq = stamp / 20 ms).
    wt02 = sorted((r["stamp_ns"], r["seq"]) for r in rt.read_topic(out, "asset_measurement") if r["id"] == 1002)
    dead = [t for t, _ in wt02 if 12 * S <= t < 26.12 * S - 1000]
    expect(not dead, f"no wt02 sample while it is dead ({len(dead)} found)")
    first = next((t, q) for t, q in wt02 if t >= 26 * S)
    expect(first == (26_120_000_000, 1306), f"wt02's new process starts at its rejoin tick, seq on the tick grid: {first}")
    expect(sum(1 for t, _ in wt02 if t >= 26 * S) == round((45 - 26.12) / 0.02),
           "wt02 ticks at every slot from its rejoin to the end")
    # The restarted ESS controller: no command while dead, then bumpless (see kill_case).
    refs = sums(out, "asset_reference", "p_ref_mw", ess)
    expect(not [t for t in refs if 19 * S <= t < 30.2 * S - 1000], "no ESS asset reference while the ESS is dead")
    before = max(t for t in refs if t < 19 * S)
    after = min(t for t in refs if t >= 30 * S)
    bump = abs(refs[after] - refs[before])
    expect(after == 30_200_000_000, f"the new ESS controller commands first at its rejoin tick ({after / S:.3f} s)")
    expect(bump <= 0.01, f"bumpless restart in real time: first command differs by {bump:.2e} MW from the held one")


if __name__ == "__main__":
    rt.run_case(globals(), "fault_")
