#!/usr/bin/python3
"""Writes a small synthetic run record in the recorder's format, for the plot_run.py tests.

The run: 60 s at a 10 Hz tick, grid frequency dips at t = 10 s to a nadir (default 49.6 Hz
three seconds later) and recovers. Assets: WT 1001, 1002 and ES 3001, 3002 publish every tick,
PV 2001 every second tick (so summing the assets needs a hold between samples).
Each asset's FC command is a known function of the frequency at its own sample time:
  P_FFR = 1 MW on the ESs while f < 49.7 Hz, P_FCR = k_i * max(0, 49.9 - f) (MW, f in Hz).
Each plant controller's and the HPPC's FROB estimate y_d_hat = (sum of its assets' latest
P_d) + FROB_OFFSET_MW, so the FROB RMSE of the record is exactly FROB_OFFSET_MW.

Usage: fake_record.py RUN_DIR [--nadir-hz F]
"""

import argparse
import math
import os

TICK_NS = 100_000_000
N_TICKS = 600
EVENT_S = 10.0
FROB_OFFSET_MW = 0.25
WALL0_NS = 1_700_000_000_000_000_000

# asset id -> (FCR gain MW/Hz, FFR MW, publish every n ticks)
ASSETS = {1001: (4.0, 0.0, 1), 1002: (4.0, 0.0, 1), 2001: (2.0, 0.0, 2),
          3001: (10.0, 1.0, 1), 3002: (10.0, 1.0, 1)}
PLANT_REF_MW = {1: 40.0, 2: 10.0, 3: 0.0}
HPP_REF_MW = sum(PLANT_REF_MW.values())


def frequency_hz(t_s, nadir_hz):
    if t_s < EVENT_S:
        return 50.0
    x = (t_s - EVENT_S) / 3.0
    return 50.0 - (50.0 - nadir_hz) * x * math.exp(1.0 - x)


def p_ffr_mw(asset, f_hz):
    return ASSETS[asset][1] if f_hz < 49.7 else 0.0


def p_fcr_mw(asset, f_hz):
    return ASSETS[asset][0] * max(0.0, 49.9 - f_hz)


def last_sample_tick(asset, k):
    every = ASSETS[asset][2]
    return k - k % every


def p_d_latest(asset, k, nadir_hz):
    """P_d of the asset's latest sample at or before tick k (what a hold gives)."""
    j = last_sample_tick(asset, k)
    f = frequency_hz(j * TICK_NS * 1e-9, nadir_hz)
    return p_ffr_mw(asset, f) + p_fcr_mw(asset, f)


class Writer:
    def __init__(self, record_dir, topic, fields):
        self.file = open(os.path.join(record_dir, topic + ".csv"), "w", newline="")
        self.file.write(",".join(["stamp_ns", "t_s", "id", "seq"] + fields +
                                 ["wall_send_ns", "wall_recv_ns"]) + "\n")
        self.seq = {}

    def row(self, stamp_ns, id_, values):
        seq = self.seq.get(id_, 0)
        self.seq[id_] = seq + 1
        wall = WALL0_NS + stamp_ns // 10
        cells = [str(stamp_ns), f"{stamp_ns * 1e-9:.9f}", str(id_), str(seq)]
        cells += [v if isinstance(v, str) else repr(float(v)) for v in values]
        cells += [str(wall), str(wall + 150_000)]
        self.file.write(",".join(cells) + "\n")

    def close(self):
        self.file.close()


def write_fake_record(run_dir, nadir_hz=49.6, topics=None, meter_ids=(0, 1, 2, 3)):
    """Writes RUN_DIR/record/*.csv; `topics` limits which files are written."""
    record_dir = os.path.join(run_dir, "record")
    os.makedirs(record_dir, exist_ok=True)
    fields = {
        "grid_frequency": ["f_hz"],
        "meter_sample": ["p_mw", "f_hz"],
        "plant_reference": ["p_ref_mw", "reserve_up_ffr_mw", "reserve_up_fcr_mw",
                            "reserve_up_frr_mw", "reserve_down_ffr_mw", "reserve_down_fcr_mw",
                            "reserve_down_frr_mw", "t_ffr_rise_s", "t_ffr_duration_s",
                            "t_ffr_fall_s", "db_ffr_hz", "db_fcr_hz", "r_fcr_pu", "p_offset_mw"],
        "plant_diagnostics": ["y_d_hat_mw", "p_ref_mw"],
        "asset_measurement": ["p_mw", "p_available_mw", "soc_pu", "status", "status_code", "f_hz"],
        "asset_diagnostics": ["p_d_mw", "p_ffr_mw", "p_fcr_mw", "malfunction"],
        "operator_command": ["agc_on", "p_frr_set_mw"],
    }
    if topics is None:
        topics = list(fields)
    writers = {t: Writer(record_dir, t, fields[t]) for t in topics}
    plant_of = {a: a // 1000 for a in ASSETS}
    for k in range(N_TICKS):
        stamp = k * TICK_NS
        t = stamp * 1e-9
        f = frequency_hz(t, nadir_hz)
        sums = {p: sum(p_d_latest(a, k, nadir_hz) for a in ASSETS if plant_of[a] == p)
                for p in PLANT_REF_MW}
        if "grid_frequency" in writers:
            writers["grid_frequency"].row(stamp, 0, [f])
        if "meter_sample" in writers:
            p_plant = {p: PLANT_REF_MW[p] + sums[p] for p in PLANT_REF_MW}
            p_all = {0: sum(p_plant.values()), **p_plant}
            for i in meter_ids:
                writers["meter_sample"].row(stamp, i, [p_all[i], f])
        if "plant_reference" in writers:
            for p, ref in PLANT_REF_MW.items():
                writers["plant_reference"].row(stamp, p, [ref, 2.0, 3.0, 1.0, 0.0, 0.0, 0.0,
                                                          0.5, 10.0, 2.0, 0.3, 0.1, 0.04, 0.0])
        if "plant_diagnostics" in writers:
            writers["plant_diagnostics"].row(
                stamp, 0, [sum(sums.values()) + FROB_OFFSET_MW, HPP_REF_MW])
            for p, ref in PLANT_REF_MW.items():
                writers["plant_diagnostics"].row(stamp, p, [sums[p] + FROB_OFFSET_MW, ref])
        for a, (_, _, every) in ASSETS.items():
            if k % every:
                continue
            ffr, fcr = p_ffr_mw(a, f), p_fcr_mw(a, f)
            if "asset_measurement" in writers:
                writers["asset_measurement"].row(
                    stamp, a, [5.0 + ffr + fcr, 8.0, 0.5 if a >= 3000 else 0.0,
                               "ASSET_STATUS_OK", 0, f])
            if "asset_diagnostics" in writers:
                writers["asset_diagnostics"].row(stamp, a, [ffr + fcr, ffr, fcr, "false"])
        if "operator_command" in writers and k % 10 == 0:
            writers["operator_command"].row(stamp, 0, ["true" if t >= 30.0 else "false", 0.0])
    for w in writers.values():
        w.close()
    return record_dir


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    parser.add_argument("--nadir-hz", type=float, default=49.6)
    args = parser.parse_args()
    print(write_fake_record(args.run_dir, args.nadir_hz))
