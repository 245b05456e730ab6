#!/usr/bin/env python3
"""hpp_analyze on the reference scenario, end to end: the exit status, the files it writes and the
verdicts it reaches.

    check_reference_run.py HPP_ANALYZE SCENARIO OUT_DIR

Checks (each failure is named; exit 1 on any):
  - exit status 0 and the Algorithm 1 choice printed for every loop;
  - OUT_DIR/analysis.json with the four loops wpp, spp, ess, hppc, and per loop the six CSV files,
    each with a header and one row per grid point (grid.points);
  - verdicts are consistent with their numbers: pass == (min_margin > 1) and
    min_margin_db == 20 log10(min_margin) for M1 and M2 of every variant;
  - the "scenario" variant is the same filter as the listed variant of equal order, so the two
    must give identical margins (two evaluations of one loop);
  - the reference scenario's design claims (paper §III, Fig. 19): every variant is nominally
    stable; on each plant loop a delay of up to T2 = 2 s breaks the robustness bound without a
    FROB (M2 fails for "none") and the scenario's FROB restores it (M2 passes).
  - the sampled-data analysis (issue #13 item 3): bode_discrete.csv per loop with one row per grid
    point below pi/T; per variant stable == (max|z| < 1); the HPPC's MISO loop with the default
    dispatch (0, 0, 1) has the SISO ESS loop's continuous margins; and the discrete loop's critical
    extra command delay of the ESS loop without FROB lies where the lockstep runs of
    launch/studies/delay_margin.yaml put strategy #2 (stable at 1.5 s, unstable at 2 s: the
    model-based estimate is an input, so #2's loop is the "none" loop), while with the scenario's
    FROB no constant delay up to the scan limit destabilises it (#3 measured stable up to 8 s).
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

LOOPS = ["wpp", "spp", "ess", "hppc"]
CSVS = ["bode_gyry.csv", "bode_gpdy.csv", "bode_gny.csv", "bode_l.csv", "robust.csv", "merits.csv"]
failures = []


def expect(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def main():
    exe, scenario, out = sys.argv[1:4]
    shutil.rmtree(out, ignore_errors=True)  # only files of this run count
    run = subprocess.run([exe, scenario, "--no-plots", "--out", out], capture_output=True, text=True)
    print(run.stdout)
    print(run.stderr, file=sys.stderr)
    expect(run.returncode == 0, f"exit status {run.returncode}, want 0")
    expect(run.stdout.count("-> choice n = ") == len(LOOPS), "an Algorithm 1 choice printed for each of the four loops")

    path = os.path.join(out, "analysis.json")
    if not os.path.isfile(path):
        expect(False, f"{path} written")
        return
    with open(path) as f:
        doc = json.load(f)
    points = doc["grid"]["points"]
    loops = {l["name"]: l for l in doc["loops"]}
    expect(sorted(loops) == sorted(LOOPS), f"loops {sorted(loops)}, want {sorted(LOOPS)}")
    if "hppc" in loops:
        check_miso(exe, scenario, out, loops)

    for name in LOOPS:
        for file in CSVS:
            p = os.path.join(out, name, file)
            if not os.path.isfile(p):
                expect(False, f"{p} written")
                continue
            with open(p) as f:
                rows = list(csv.reader(f))
            expect(len(rows) >= 2 and all(len(r) == len(rows[0]) for r in rows), f"{p}: a header and full rows")
            if file != "merits.csv":
                expect(len(rows) == points + 1, f"{p}: {len(rows) - 1} rows, want one per grid point ({points})")
        if name not in loops:
            continue
        loop = loops[name]
        variants = {v["label"]: v for v in loop["variants"]}
        for label, v in variants.items():
            expect(v["nominal_stable"] is True, f"{name}/{label}: nominally stable")
            for m in ("m1", "m2"):
                margin = v[m]["min_margin"]
                expect(v[m]["pass"] == (margin > 1.0), f"{name}/{label}/{m}: pass == (min_margin {margin} > 1)")
                if isinstance(margin, (int, float)) and margin > 0:
                    expect(abs(v[m]["min_margin_db"] - 20 * math.log10(margin)) < 1e-9,
                           f"{name}/{label}/{m}: min_margin_db is 20 log10(min_margin)")
        scen = variants.get("scenario")
        twin = next((v for l, v in variants.items() if l != "scenario" and scen and v["order"] == scen["order"]
                     and v["omega_c_rad_s"] == scen["omega_c_rad_s"]), None)
        if scen and twin:
            for m in ("m1", "m2"):
                expect(scen[m]["min_margin"] == twin[m]["min_margin"],
                       f"{name}: the scenario filter and the equal listed one give the same {m} margin")
        # Sampled-data loop.
        period = loop["period_s"]
        p = os.path.join(out, name, "bode_discrete.csv")
        if os.path.isfile(p):
            with open(p) as f:
                rows = list(csv.reader(f))
            nyq = math.pi / period
            expect(all(float(r[0]) < nyq for r in rows[1:]), f"{p}: only frequencies below pi/T = {nyq:.4g} rad/s")
            expect(len(rows) > 100 and all(len(r) == len(rows[0]) for r in rows), f"{p}: a header and full rows")
        else:
            expect(False, f"{p} written")
        for label, v in variants.items():
            d = v.get("discrete")
            expect(d is not None, f"{name}/{label}: a discrete analysis")
            if d is None or "unavailable" in d:
                continue
            expect(d["stable"] == (d["max_abs_pole"] < 1.0), f"{name}/{label}: discrete stable == (max|z| {d['max_abs_pole']} < 1)")
            expect(d["m1_pass"] == (d["m1_min_margin_db"] > 0), f"{name}/{label}: discrete M1 pass == (margin > 0 dB)")
        if name == "ess":
            crit = variants["none"]["discrete"]["critical_extra_delay_s"]
            expect(crit is not None and 1.5 < crit < 2.0,
                   f"ess/none: discrete critical extra delay {crit} s in (1.5, 2.0) s, where lockstep runs put #2")
            expect(scen["discrete"]["critical_extra_delay_s"] is None,
                   "ess/scenario: no critical delay up to the scan limit with the FROB (lockstep: #3 stable to 8 s)")
        if name != "hppc":
            expect(loop["m2"]["t2_s"] == 2.0, f"{name}: M2 up to T2 = 2 s")
            expect(variants["none"]["m2"]["pass"] is False, f"{name}: M2 fails without a FROB")
            expect(scen is not None and scen["m2"]["pass"] is True, f"{name}: M2 passes with the scenario's FROB")


def check_miso(exe, scenario, out, loops):
    """The MISO HPPC loop from the command line: explicit weights 0,0,1 give the default run's HPPC
    loop (the dispatcher's weights), weights on the SPP give another one."""
    def hppc(weights):
        d = out + "_miso_" + weights.replace(",", "_")
        shutil.rmtree(d, ignore_errors=True)
        r = subprocess.run([exe, scenario, "--no-plots", "--plant", "hppc", "--hppc-dispatch", weights, "--out", d],
                           capture_output=True, text=True)
        expect(r.returncode == 0, f"--hppc-dispatch {weights}: exit status {r.returncode}")
        with open(os.path.join(d, "analysis.json")) as f:
            return {v["label"]: v for v in json.load(f)["loops"][0]["variants"]}
    base = {v["label"]: v for v in loops["hppc"]["variants"]}
    same, spp = hppc("0,0,1"), hppc("0,1,0")
    for label in ("none", "scenario"):
        expect(same[label]["m2"]["min_margin"] == base[label]["m2"]["min_margin"],
               f"hppc/{label}: weights 0,0,1 reproduce the default MISO loop")
        expect(spp[label]["m2"]["min_margin"] != base[label]["m2"]["min_margin"],
               f"hppc/{label}: weights on the SPP change the loop")


if __name__ == "__main__":
    main()
    if failures:
        print(f"{len(failures)} check(s) failed")
        sys.exit(1)
    print("all checks passed")
