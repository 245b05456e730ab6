#!/usr/bin/python3
"""Tests of launch/plot_run.py on synthetic records from fake_record.py.

  plot_run_test.py --case full|partial|compare|functions|gzip --script PATH/plot_run.py --work DIR

Exit 0 = pass, 1 = fail, 77 = skipped (numpy or matplotlib missing in this python).
"""

import argparse
import importlib.util
import os
import shutil
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print(f"FAIL: {message}", file=sys.stderr)


def png_size(path):
    """(width, height) from the IHDR chunk, or None if the file is not a PNG."""
    with open(path, "rb") as f:
        head = f.read(24)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def run_script(script, args):
    proc = subprocess.run([sys.executable, script] + args, capture_output=True, text=True,
                          timeout=60)
    check("Traceback" not in proc.stderr, f"plot_run.py {args} crashed:\n{proc.stderr}")
    return proc


def fresh(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def check_png(path):
    check(os.path.isfile(path), f"{path} not written")
    if os.path.isfile(path):
        size = png_size(path)
        check(size is not None, f"{path} is not a PNG")
        check(os.path.getsize(path) > 10_000, f"{path} suspiciously small "
                                              f"({os.path.getsize(path)} bytes)")
        if size:
            check(size[0] >= 600 and size[1] >= 300, f"{path} has size {size}")


ALL_PLOTS = ["frequency.png", "hpp_power.png", "plant_power.png", "frob.png", "asset_fc.png"]


def case_full(script, work):
    import fake_record
    run = fresh(os.path.join(work, "run"))
    fake_record.write_fake_record(run)
    with open(os.path.join(run, "summary.json"), "w") as f:
        f.write('{"scenario": "fake_benchmark", "nadir_hz": 49.6}')
    proc = run_script(script, [run])
    check(proc.returncode == 0, f"exit code {proc.returncode}, stderr:\n{proc.stderr}")
    for name in ALL_PLOTS:
        check_png(os.path.join(run, "plots", name))
    listed = [os.path.basename(line) for line in proc.stdout.split()]
    check(sorted(listed) == sorted(ALL_PLOTS), f"stdout lists {listed}")
    check("note" not in proc.stderr, f"unexpected notes on a complete record:\n{proc.stderr}")


def case_partial(script, work):
    import fake_record
    # Frequency and plant meters only, no HPP meter (id 0), header-only plant_diagnostics, a
    # damaged last line in grid_frequency, no asset topics at all.
    run = fresh(os.path.join(work, "run"))
    record = fake_record.write_fake_record(run, topics=["grid_frequency", "meter_sample"],
                                           meter_ids=(1, 2, 3))
    with open(os.path.join(record, "plant_diagnostics.csv"), "w") as f:
        f.write("stamp_ns,t_s,id,seq,y_d_hat_mw,p_ref_mw,wall_send_ns,wall_recv_ns\n")
    with open(os.path.join(record, "grid_frequency.csv"), "a") as f:
        f.write("60000000000,60.0,0,60")  # cut short by a crash
    with open(os.path.join(run, "summary.json"), "w") as f:
        f.write("{ not json")
    proc = run_script(script, [run])
    check(proc.returncode == 0, f"exit code {proc.returncode}, stderr:\n{proc.stderr}")
    plots = os.path.join(run, "plots")
    check_png(os.path.join(plots, "frequency.png"))
    check_png(os.path.join(plots, "plant_power.png"))
    for name in ("hpp_power.png", "frob.png", "asset_fc.png"):
        check(not os.path.exists(os.path.join(plots, name)), f"{name} written without data")
    for expected in ("asset_diagnostics.csv missing", "plant_diagnostics.csv has no samples",
                     "summary.json unreadable"):
        check(expected in proc.stderr, f"no note '{expected}' in:\n{proc.stderr}")

    empty = fresh(os.path.join(work, "empty_run"))  # no record/ at all
    proc = run_script(script, [empty])
    check(proc.returncode == 1, f"empty run: exit code {proc.returncode} (want 1)")
    check(not os.path.exists(os.path.join(empty, "plots")), "empty run: plots/ created")
    proc = run_script(script, [os.path.join(work, "no_such_run")])
    check(proc.returncode == 2, f"missing run folder: exit code {proc.returncode} (want 2)")
    check("no_such_run" in proc.stderr, "missing run folder not named in the error")


def case_compare(script, work):
    import fake_record
    a = fresh(os.path.join(work, "run_a"))
    b = fresh(os.path.join(work, "run_b"))
    fake_record.write_fake_record(a, nadir_hz=49.6, topics=["grid_frequency", "meter_sample"])
    fake_record.write_fake_record(b, nadir_hz=49.75, topics=["grid_frequency", "meter_sample"])
    out = os.path.join(work, "cmp", "compare.png")
    proc = run_script(script, ["--compare", a, b, os.path.join(work, "missing_run"),
                               "--label", "frob", "none", "--label", "ghost", "--out", out])
    check(proc.returncode == 0, f"exit code {proc.returncode}, stderr:\n{proc.stderr}")
    check_png(out)
    check("missing_run missing" in proc.stderr, f"missing run not noted:\n{proc.stderr}")
    proc = run_script(script, ["--compare", a, b, "--label", "only-one", "--out", out])
    check(proc.returncode == 2, f"label count mismatch: exit code {proc.returncode} (want 2)")


def case_functions(script, work):
    import numpy as np
    import fake_record
    spec = importlib.util.spec_from_file_location("plot_run", script)
    pr = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pr)

    # Hold: value of the latest sample at or before each query, NaN before the first.
    held = pr.zoh_at([1.0, 2.0, 4.0], [10.0, 20.0, 40.0], [0.5, 1.0, 1.5, 3.9, 4.0, 9.0])
    check(np.isnan(held[0]), "zoh_at before the first sample must be NaN")
    check(np.allclose(held[1:], [10.0, 10.0, 20.0, 40.0, 40.0]), f"zoh_at gave {held}")

    # Two series sampled at different times: sum on the union grid, 0 before a first sample.
    t, s = pr.zoh_sum([([0.0, 2.0], [1.0, 3.0]), ([1.0, 3.0], [10.0, 30.0])])
    check(np.allclose(t, [0.0, 1.0, 2.0, 3.0]), f"zoh_sum grid {t}")
    check(np.allclose(s, [1.0, 11.0, 13.0, 33.0]), f"zoh_sum values {s}")

    # RMSE of a constant offset is the offset; of a +-e alternating error is e.
    check(abs(pr.rmse([0, 1, 2], [1.5, 2.5, 3.5], [0, 1, 2], [1, 2, 3]) - 0.5) < 1e-12,
          "rmse of a 0.5 offset")
    check(abs(pr.rmse([0, 1, 2, 3], [0.2, -0.2, 0.2, -0.2], [0], [0.0]) - 0.2) < 1e-12,
          "rmse of +-0.2 against a held 0")

    # Decimation keeps the extremes and the end points and bounds the count.
    n = 1_000_003
    tt = np.arange(n) * 1e-3
    yy = np.sin(tt)
    yy[123_457] = 5.0
    yy[777_777] = -7.0
    td, yd = pr.decimate(tt, yy, 2000)
    check(td.size <= 2000 + 4, f"decimate kept {td.size} points")
    check(yd.max() == 5.0 and yd.min() == -7.0, "decimate lost a spike")
    check(td[0] == tt[0] and td[-1] == tt[-1], "decimate lost an end point")
    check(bool(np.all(np.diff(td) > 0)), "decimate broke the time order")
    t_small, _ = pr.decimate(tt[:100], yy[:100], 2000)
    check(t_small.size == 100, "decimate must not touch short series")

    # Reading a record: strings and booleans in unused columns, the asset hold, the RMSE.
    run = fresh(os.path.join(work, "run"))
    record = fake_record.write_fake_record(run)
    diag = pr.read_table(record, "asset_diagnostics", ["p_d_mw", "p_ffr_mw", "malfunction"])
    check(diag is not None and diag.ids() == sorted(fake_record.ASSETS), "asset ids")
    if diag is not None:
        n_rows = sum(fake_record.N_TICKS // e for _, _, e in fake_record.ASSETS.values())
        check(diag.columns["id"].size == n_rows, f"{diag.columns['id'].size} rows, want {n_rows}")
        check(float(np.max(diag.columns["malfunction"])) == 0.0, "false must read as 0")
        t_pv, _ = diag.series(2001, "p_d_mw")
        check(np.allclose(np.diff(t_pv), 0.2), "PV samples every 0.2 s")
    meas = pr.read_table(record, "asset_measurement", ["p_mw", "f_hz"])
    check(meas is not None and meas.has("f_hz"), "status strings must not stop the reader")
    est = pr.read_table(record, "plant_diagnostics", ["y_d_hat_mw"])
    members = [diag.series(a, "p_d_mw") for a in diag.ids()]
    t_true, y_true = pr.zoh_sum(members)
    t_est, y_est = est.series(0, "y_d_hat_mw")
    value = pr.rmse(t_est, y_est, t_true, y_true)
    check(abs(value - fake_record.FROB_OFFSET_MW) < 1e-9,
          f"HPPC FROB RMSE {value}, want {fake_record.FROB_OFFSET_MW}")
    ess = [diag.series(a, "p_ffr_mw") for a in diag.ids() if a // 1000 == 3]
    _, ffr = pr.zoh_sum(ess)
    check(abs(float(ffr.max()) - 2.0) < 1e-12, f"ESS sum P_FFR max {ffr.max()}, want 2 MW")


def case_gzip(script, work):
    """A gzip-compressed record (the recorder's default) is read like the plain one: the same
    tables, all plots, no notes; a .gz cut short is read up to the cut with a note."""
    import gzip
    import numpy as np
    import fake_record
    spec = importlib.util.spec_from_file_location("plot_run", script)
    pr = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pr)
    plain = fresh(os.path.join(work, "plain"))
    fake_record.write_fake_record(plain)
    run = fresh(os.path.join(work, "run"))
    os.makedirs(os.path.join(run, "record"))
    for name in os.listdir(os.path.join(plain, "record")):
        with open(os.path.join(plain, "record", name), "rb") as src, \
                gzip.open(os.path.join(run, "record", name + ".gz"), "wb") as dst:
            dst.write(src.read())
    check(not any(n.endswith(".csv") for n in os.listdir(os.path.join(run, "record"))),
          "the compressed run has no plain CSV left")
    fields = ["p_mw", "p_available_mw", "soc_pu", "status_code"]
    a = pr.read_table(os.path.join(plain, "record"), "asset_measurement", fields)
    b = pr.read_table(os.path.join(run, "record"), "asset_measurement", fields)
    check(a is not None and b is not None, "asset_measurement read from both records")
    if a is not None and b is not None:
        for col in ["id", "t_s"] + fields:
            check(np.array_equal(a.columns[col], b.columns[col]), f"column {col} differs between .csv and .csv.gz")
    proc = run_script(script, [run])
    check(proc.returncode == 0, f"exit code {proc.returncode}, stderr:\n{proc.stderr}")
    for name in ALL_PLOTS:
        check_png(os.path.join(run, "plots", name))
    check("note" not in proc.stderr, f"unexpected notes on a complete compressed record:\n{proc.stderr}")
    path = os.path.join(run, "record", "grid_frequency.csv.gz")
    with open(path, "rb") as f:
        raw = f.read()
    with open(path, "wb") as f:
        f.write(raw[: len(raw) // 2])
    g = pr.read_table(os.path.join(run, "record"), "grid_frequency", ["f_hz"])
    full = pr.read_table(os.path.join(plain, "record"), "grid_frequency", ["f_hz"])
    check(g is not None and 0 < len(g.columns["t_s"]) < len(full.columns["t_s"]),
          "a truncated .csv.gz gives the rows before the cut")


CASES = {"full": case_full, "partial": case_partial, "compare": case_compare,
         "functions": case_functions, "gzip": case_gzip}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--case", choices=sorted(CASES), required=True)
    parser.add_argument("--script", required=True)
    parser.add_argument("--work", required=True)
    args = parser.parse_args()
    try:
        import numpy  # noqa: F401
        if args.case != "functions":
            import matplotlib  # noqa: F401
    except ImportError as e:
        print(f"SKIP: {sys.executable} lacks {e.name} (install python3-numpy / "
              f"python3-matplotlib)")
        return 77
    os.makedirs(args.work, exist_ok=True)
    CASES[args.case](os.path.abspath(args.script), os.path.abspath(args.work))
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed", file=sys.stderr)
        return 1
    print(f"plot_run {args.case}: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
