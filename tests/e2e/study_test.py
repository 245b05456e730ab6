#!/usr/bin/env python3
"""End-to-end tests of the paper's studies (issue #6) on the small plant, in process:

  study_test.py --bin BUILD/bin --launch LAUNCH_DIR --work DIR --case NAME

Cases:
  delay_comparison  distributed rise time does not grow with T_cd, centralized grows (Table I);
                    the report beside the paper's numbers is written
  robust_params     #3 deviates from #1 less than #2 does at both δ bounds (Fig. 18)
  robust_delay      under a large time-varying delay #2 degrades markedly, #3 stays near #1 (Fig. 21)
  robust_malfunction #2 over-compensates an unknown FC malfunction, #3 stays near #1 (Fig. 20)
  delay_margin      a constant plant->asset delay: #2's ESS loop goes unstable above a critical
                    delay, #3 stays stable at every delay (issue #13)
  sweep_cli         --sweep key=v1,v2 gives one row per case with the swept key as a column
  bad_study         a study file with a mistake is refused with file:line and field
Tolerances are stated in each check. Standard library only.
"""
import csv
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import record_tools as rt  # noqa: E402
from record_tools import expect  # noqa: E402

SMALL = "benchmark_wpp_ess_small.yaml"


def run_study(args, study, out, extra=(), check=True):
    cmd = [os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, "studies", study + ".yaml"),
           "--base", os.path.join(args.launch, SMALL), "--inprocess", "--jobs", "2", "--out", out, "--overwrite"] + list(extra)
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=1200)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed with {proc.returncode}:\n{proc.stdout}\n{proc.stderr}")
    return proc


def table(out):
    rows = list(csv.DictReader(open(os.path.join(out, "table.csv"), newline="")))
    for r in rows:
        for k, v in list(r.items()):
            try:
                r[k] = float(v)
            except (TypeError, ValueError):
                pass
    return rows


def pick(rows, **values):
    match = [r for r in rows if all(str(r[k]) == str(v) or r[k] == v for k, v in values.items())]
    if len(match) != 1:
        raise AssertionError(f"expected one row for {values}, got {len(match)}")
    return match[0]


def case_delay_comparison(args):
    out = os.path.join(args.work, "delay")
    run_study(args, "delay_comparison", out)
    rows = table(out)
    expect(len(rows) == 8 and all(r["complete"] == "true" for r in rows), "8 complete cases")
    dist = [pick(rows, architecture="distributed", T_cd_s=t)["rise_time_s"] for t in (0.0, 0.1, 1.0, 2.0)]
    cent = [pick(rows, architecture="centralized", T_cd_s=t)["rise_time_s"] for t in (0.0, 0.1, 1.0, 2.0)]
    print("rise times distributed", dist, "centralized", cent)
    expect(max(dist) - min(dist) <= 0.1, f"distributed rise time independent of T_cd within 0.1 s: {dist}")
    expect(all(b >= a - 0.05 for a, b in zip(cent, cent[1:])), f"centralized rise time does not fall with T_cd: {cent}")
    expect(cent[-1] >= cent[0] + 1.0, f"centralized rise time grows by >= 1 s from T_cd 0 to 2 s: {cent}")
    expect(cent[0] > dist[0] + 0.5, f"centralized slower than distributed even without delay: {cent[0]} vs {dist[0]}")
    # The runs are long enough to judge the ringing after the step (120 s: 3 windows of 20 s).
    verdicts = {(r["architecture"], r["T_cd_s"]): r["stability_HPP"] for r in rows}
    expect("too short" not in verdicts.values(), f"every case gets a stability verdict: {verdicts}")
    expect(all(v == "stable" for (a, _), v in verdicts.items() if a == "distributed"),
           f"distributed: stable at every delay {verdicts}")
    c2 = pick(rows, architecture="centralized", T_cd_s=2.0)
    c0 = pick(rows, architecture="centralized", T_cd_s=0.0)
    expect(c2["stability_HPP"] in ("oscillating", "unstable"), f"centralized at T_cd = 2 s rings: {c2['stability_HPP']}")
    expect(c2["response_peak_mw"] > 1.5 * c0["response_peak_mw"],
           f"and overshoots: peak {c2['response_peak_mw']} MW against {c0['response_peak_mw']} MW at T_cd = 0")
    report = open(os.path.join(out, "report.md")).read()
    expect("Table I" in report and "| centralized | 2 | 4.6 |" in report, "report.md puts the paper's Table I beside ours")
    expect(os.path.exists(os.path.join(out, "plots", "overlay_T_cd_s_2.png")), "overlay plot per delay")


def robust(args, study):
    out = os.path.join(args.work, study)
    run_study(args, study, out, ["--no-plots"])
    rows = table(out)
    expect(all(r["complete"] == "true" for r in rows), f"{study}: every case complete")
    return rows


def case_robust_params(args):
    rows = robust(args, "robust_params")
    for bound in ("lower", "upper"):
        d2 = pick(rows, strategy="model_based", bounds=bound)["deviation_rms_mw"]
        d3 = pick(rows, strategy="frob", bounds=bound)["deviation_rms_mw"]
        expect(d3 < 0.5 * d2, f"{bound} bounds: #3 deviates from #1 less than half as much as #2 ({d3:.4f} vs {d2:.4f} MW rms)")


def case_robust_delay(args):
    rows = robust(args, "robust_delay")
    peak = pick(rows, strategy="open_loop", T_s=0.0)
    d2_0 = pick(rows, strategy="model_based", T_s=0.0)["deviation_rms_mw"]
    d2 = pick(rows, strategy="model_based", T_s=2.0)["deviation_rms_mw"]
    d3 = pick(rows, strategy="frob", T_s=2.0)
    expect(d2 > 1.5 * d2_0, f"#2 degrades with the delay: rms deviation {d2_0:.4f} -> {d2:.4f} MW")
    expect(d2 > 2.0 * d3["deviation_rms_mw"], f"at T = 2 s #2 deviates > 2x more than #3 ({d2:.4f} vs {d3['deviation_rms_mw']:.4f})")
    # Tolerance for #3: its largest deviation from #1 within 5 % of #1's response peak.
    expect(d3["deviation_max_mw"] < 0.05 * peak["response_peak_mw"],
           f"#3 stays within 5 % of #1's response peak ({d3['deviation_max_mw']:.4f} vs {peak['response_peak_mw']:.3f} MW)")


def case_delay_margin(args):
    rows = robust(args, "delay_margin")
    ts = sorted({r["T_s"] for r in rows})
    v2 = {t: pick(rows, strategy="model_based", T_s=t)["stability_ESS"] for t in ts}
    v3 = {t: pick(rows, strategy="frob", T_s=t)["stability_ESS"] for t in ts}
    expect(all(v == "stable" for v in v3.values()), f"#3 (FROB): the ESS loop is stable at every delay {v3}")
    expect(v2[0.0] == "stable" and v2[max(ts)] == "unstable", f"#2: stable without delay, unstable at {max(ts)} s {v2}")
    first = min(t for t in ts if v2[t] == "unstable")
    expect(all(v2[t] == "unstable" for t in ts if t >= first), f"#2: unstable at every delay from {first} s on {v2}")
    # hpp_analyze's M2 (a sufficient condition) guarantees #2's loop for T <= 0.5 s: no run may
    # contradict it.
    expect(first > 0.5, f"the measured critical delay {first} s is above the one M2 guarantees (0.5 s)")


def case_robust_malfunction(args):
    rows = robust(args, "robust_malfunction")
    for frac in (0.25, 0.5):
        d2 = pick(rows, strategy="model_based", malfunction=frac)["deviation_rms_mw"]
        d3 = pick(rows, strategy="frob", malfunction=frac)["deviation_rms_mw"]
        expect(d2 > 2.0 * d3, f"{frac:.0%} malfunction: #2 over-compensates (rms deviation {d2:.4f} MW) vs #3 ({d3:.4f} MW)")
    ideal = pick(rows, strategy="open_loop", malfunction=0.5)
    d3 = pick(rows, strategy="frob", malfunction=0.5)
    expect(d3["deviation_max_mw"] < 0.05 * ideal["response_peak_mw"],
           f"50 %: #3 within 5 % of #1's response peak ({d3['deviation_max_mw']:.4f} vs {ideal['response_peak_mw']:.3f} MW)")
    d2_0 = pick(rows, strategy="model_based", malfunction=0.0)["deviation_rms_mw"]
    d2_5 = pick(rows, strategy="model_based", malfunction=0.5)["deviation_rms_mw"]
    expect(d2_5 > d2_0, f"#2's error grows with the malfunctioning share ({d2_0:.4f} -> {d2_5:.4f})")


def case_sweep_cli(args):
    out = os.path.join(args.work, "sweep")
    cmd = [os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, SMALL), "--inprocess", "--no-plots",
           "--out", out, "--overwrite", "--set", "duration_s=40", "--set", "events=[{at_s: 10, kind: load_step, pu: 0.05}]",
           "--sweep", "hpp.strategy=frob,none", "--sweep", "seed=1,2"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    expect(proc.returncode == 0, f"sweep ran: {proc.stdout[-300:]} {proc.stderr[-300:]}")
    rows = table(out)
    expect(len(rows) == 4, "2 x 2 sweep gives 4 rows")
    header = open(os.path.join(out, "table.csv")).readline().strip().split(",")
    expect(header[:3] == ["case", "hpp.strategy", "seed"], f"swept keys are the first columns: {header[:3]}")
    e_frob = pick(rows, **{"hpp.strategy": "frob", "seed": 1.0})["response_energy_30s_mws"]
    e_none = pick(rows, **{"hpp.strategy": "none", "seed": 1.0})["response_energy_30s_mws"]
    expect(e_none < 0.5 * e_frob, f"the table shows counteraction without FROB ({e_none:.2f} vs {e_frob:.2f} MW s)")
    md = open(os.path.join(out, "table.md")).read()
    expect(md.count("\n") == 6, "table.md: header, rule and 4 rows")


def case_bad_study(args):
    bad = os.path.join(args.work, "bad_study.yaml")
    with open(os.path.join(args.launch, "studies", "delay_comparison.yaml")) as f:
        text = f.read()
    text = text.replace("scenario: ../benchmark_wpp_ess.yaml", "scenario: " + os.path.join(args.launch, "benchmark_wpp_ess.yaml"))
    with open(bad, "w") as f:
        f.write(text.replace("values: [distributed, centralized]", "values: [distributed, centralised]"))
    exe = os.path.join(args.bin, "hpp_launch")
    p = subprocess.run([exe, bad, "--inprocess", "--out", os.path.join(args.work, "b1")], capture_output=True, text=True)
    expect(p.returncode == 2 and "case 4" in p.stderr and "hpp.architecture" in p.stderr and "centralised" in p.stderr,
           f"a bad value is refused before anything runs, naming the case and field: {p.stderr.strip()}")
    with open(bad, "w") as f:
        f.write(text.replace("    T_cd_s:\n", "    T_cd_s:\n      valeus: [1]\n"))
    p = subprocess.run([exe, bad, "--inprocess", "--out", os.path.join(args.work, "b2")], capture_output=True, text=True)
    expect(p.returncode == 2 and "bad_study.yaml:" in p.stderr and "valeus" in p.stderr,
           f"an unknown key in a study is refused with file:line: {p.stderr.strip()}")
    p = subprocess.run([exe, os.path.join(args.launch, SMALL), "--sweep", "hpp.strategy", "--out", os.path.join(args.work, "b3")],
                       capture_output=True, text=True)
    expect(p.returncode == 2 and "--sweep" in p.stderr, f"a malformed --sweep is refused: {p.stderr.strip()}")


if __name__ == "__main__":
    rt.run_case(globals(), "study_")
