#!/usr/bin/python3
"""Plots of one HPP emulator run record (or an overlay of several runs).

Usage:
  /usr/bin/python3 launch/plot_run.py RUN_DIR [--max-points N]
      reads RUN_DIR/record/<topic>.csv.gz or <topic>.csv (and RUN_DIR/summary.json for the title, if present)
      and writes into RUN_DIR/plots/:
        frequency.png    grid frequency and HPP PoC meter frequency, 49.9 / 49.7 Hz lines
        hpp_power.png    HPP PoC power vs the HPPC reference (plant_diagnostics id 0)
        plant_power.png  one panel per plant: PoC power vs its reference(s)
        frob.png         per plant and HPPC: FROB estimate y_d_hat vs sum of the assets' P_d
        asset_fc.png     per plant: sum of P_FFR and sum of P_FCR of its assets
  /usr/bin/python3 launch/plot_run.py --compare RUN_A RUN_B ... [--label A B ...] [--out FILE]
      overlays grid frequency and HPP PoC power of several runs in one PNG (default
      compare.png in the current directory).

Record format (written by the recorder): one CSV per topic, a header row, one row per sample
sorted by (stamp_ns, id, seq); common columns stamp_ns, t_s, id, seq, the message fields
(nested structs flattened with '_'), wall_send_ns, wall_recv_ns. Meter and plant ids: 0 HPP,
1 WPP, 2 SPP, 3 ESS. Asset ids 1001.. (WT), 2001.. (PV), 3001.. (ES); plant = id // 1000.

Missing files, columns or ids are skipped with a note on stderr, never a crash.
Exit status: 0 when at least one PNG was written, 1 when none could be, 2 on usage errors.
Runs on Debian's python3 with python3-numpy and python3-matplotlib (no pandas needed).
"""

import argparse
import csv
import gzip
import json
import math
import os
import sys

import numpy as np

PLANT_NAMES = {0: "HPP", 1: "WPP", 2: "SPP", 3: "ESS"}
PLANT_IDS = (1, 2, 3)
HPP_ID = 0
F_FCR_HZ = 49.9   # lines drawn on the frequency plots
F_FFR_HZ = 49.7
DEFAULT_MAX_POINTS = 20000


def note(message):
    print(f"plot_run: note: {message}", file=sys.stderr)


# ---------------------------------------------------------------------------------------------
# Reading


class Table:
    """Selected numeric columns of one topic CSV: t_s, id and the requested fields."""

    def __init__(self, name, columns):
        self.name = name
        self.columns = columns  # dict name -> 1-D float array
        self._ids = [int(i) for i in np.unique(columns["id"])]

    def has(self, field):
        return field in self.columns

    def ids(self):
        return self._ids

    def series(self, id_, field):
        """(t_s, values) of one id, in record order (time-sorted)."""
        mask = self.columns["id"] == id_
        return self.columns["t_s"][mask], self.columns[field][mask]


def _to_float(text):
    text = text.strip()
    low = text.lower()
    if low in ("true", "false"):
        return 1.0 if low == "true" else 0.0
    return float(text)


def record_path(record_dir, topic):
    """record/<topic>.csv.gz (the recorder's default) when it exists, else record/<topic>.csv."""
    path = os.path.join(record_dir, topic + ".csv")
    return path + ".gz" if os.path.isfile(path + ".gz") else path


def open_record(path):
    """A record file as text (gzip-decoded for .gz)."""
    if path.endswith(".gz"):
        return gzip.open(path, "rt", newline="")
    return open(path, newline="")


def read_table(record_dir, topic, fields):
    """Reads t_s, id and those of `fields` that exist from record/<topic>.csv[.gz].

    Returns None (after a note) when the file is missing, empty or lacks id/time columns.
    Uses numpy's C loadtxt on the selected columns only; falls back to the csv module (which
    also accepts true/false) when a value does not parse as a number.
    """
    path = record_path(record_dir, topic)
    if not os.path.isfile(path):
        note(f"{path} missing, skipped")
        return None
    with open_record(path) as f:
        header = next(csv.reader(f), None)
    if not header:
        note(f"{path} is empty, skipped")
        return None
    header = [h.strip() for h in header]
    index = {h: i for i, h in enumerate(header)}
    if "id" not in index or ("t_s" not in index and "stamp_ns" not in index):
        note(f"{path} has no id / t_s / stamp_ns column, skipped")
        return None
    time_col = "t_s" if "t_s" in index else "stamp_ns"
    wanted = ["id", time_col]
    for field in fields:
        if field in index:
            wanted.append(field)
        else:
            note(f"{path}: column {field} missing")
    usecols = [index[w] for w in wanted]
    data = None
    try:
        with open_record(path) as f:
            data = np.loadtxt(f, delimiter=",", skiprows=1, usecols=usecols, dtype=np.float64,
                              ndmin=2)
    except (ValueError, EOFError, OSError):  # EOFError / OSError: a .gz cut short
        rows = []
        with open_record(path) as f:
            reader = csv.reader(f)
            next(reader, None)
            try:
                for row in reader:
                    try:
                        rows.append([_to_float(row[i]) for i in usecols])
                    except (ValueError, IndexError):
                        continue  # a damaged line (e.g. cut short by a crash)
            except (EOFError, OSError) as e:
                note(f"{path}: {e}; using the {len(rows)} rows before it")
        data = np.array(rows, dtype=np.float64).reshape(-1, len(usecols))
    if data.shape[0] == 0:
        note(f"{path} has no samples, skipped")
        return None
    columns = {w: data[:, k] for k, w in enumerate(wanted)}
    if time_col == "stamp_ns":
        columns["t_s"] = columns.pop("stamp_ns") * 1e-9
    return Table(topic, columns)


def read_summary(run_dir):
    path = os.path.join(run_dir, "summary.json")
    if not os.path.isfile(path):
        return {}
    try:
        with open(path) as f:
            summary = json.load(f)
        return summary if isinstance(summary, dict) else {}
    except (OSError, ValueError) as e:
        note(f"{path} unreadable ({e}), ignored")
        return {}


def run_title(run_dir, summary):
    name = os.path.basename(os.path.normpath(run_dir))
    for key in ("scenario", "scenario_name", "name"):
        value = summary.get(key)
        if isinstance(value, str) and value:
            name = f"{value} ({name})"
            break
    if summary.get("complete") is False or summary.get("incomplete") is True:
        name += " [INCOMPLETE]"
    return name


# ---------------------------------------------------------------------------------------------
# Signal helpers (pure numpy; imported by the tests)


def zoh_at(t_src, y_src, t_query, before=np.nan):
    """Zero-order hold of samples (t_src sorted) at t_query; `before` ahead of the first one."""
    t_src = np.asarray(t_src, dtype=float)
    y_src = np.asarray(y_src, dtype=float)
    t_query = np.asarray(t_query, dtype=float)
    idx = np.searchsorted(t_src, t_query, side="right") - 1
    out = np.full(t_query.shape, before, dtype=float)
    ok = idx >= 0
    out[ok] = y_src[idx[ok]]
    return out


def zoh_sum(series_list):
    """Sum of several (t, y) series on the union of their sample times, each held (ZOH)
    between its own samples and counted as 0 before its first sample. Returns (t, sum)."""
    series_list = [(np.asarray(t, float), np.asarray(y, float)) for t, y in series_list if len(t)]
    if not series_list:
        return np.array([]), np.array([])
    grid = np.unique(np.concatenate([t for t, _ in series_list]))
    total = np.zeros_like(grid)
    for t, y in series_list:
        total += zoh_at(t, y, grid, before=0.0)
    return grid, total


def rmse(t_est, y_est, t_truth, y_truth):
    """RMS of (estimate - truth), truth held (ZOH) at the estimate's sample times."""
    truth = zoh_at(t_truth, y_truth, t_est)
    err = np.asarray(y_est, float) - truth
    err = err[np.isfinite(err)]
    return float(math.sqrt(np.mean(err * err))) if err.size else float("nan")


def decimate(t, y, max_points):
    """At most ~max_points points keeping each bucket's min and max (spikes stay visible)."""
    t = np.asarray(t)
    y = np.asarray(y)
    n = t.size
    if max_points < 4 or n <= max_points:
        return t, y
    buckets = max_points // 2
    size = int(math.ceil(n / buckets))
    usable = (n // size) * size
    yb = y[:usable].reshape(-1, size)
    base = np.arange(yb.shape[0]) * size
    i_min = base + np.argmin(yb, axis=1)
    i_max = base + np.argmax(yb, axis=1)
    keep = np.unique(np.concatenate([i_min, i_max, np.arange(usable, n), [0, n - 1]]))
    return t[keep], y[keep]


# ---------------------------------------------------------------------------------------------
# Plotting


PANEL_HEIGHT_IN = 3.0
FIG_WIDTH_IN = 10.0


def _layout(fig, nrows, suptitle=False):
    """Fixed margins in inches (tight_layout costs a full extra draw of every figure)."""
    height = fig.get_figheight()
    top_in = 0.75 if suptitle else 0.45
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.55 / height, top=1.0 - top_in / height,
                        hspace=0.45 if nrows > 1 else 0.2)


def _panels(plt, nrows, suptitle=False):
    fig, axes = plt.subplots(nrows, 1, figsize=(FIG_WIDTH_IN, 1.0 + PANEL_HEIGHT_IN * nrows),
                             sharex=True, squeeze=False)
    _layout(fig, nrows, suptitle)
    return fig, axes[:, 0]


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


class Plotter:
    def __init__(self, run_dir, max_points, dpi=100):
        self.run_dir = run_dir
        self.record_dir = os.path.join(run_dir, "record")
        self.plot_dir = os.path.join(run_dir, "plots")
        self.max_points = max_points
        self.dpi = dpi
        self.title = run_title(run_dir, read_summary(run_dir))
        self.written = []
        self._plt = None
        self._cache = {}

    @property
    def plt(self):
        if self._plt is None:  # matplotlib is imported only when there is something to draw
            self._plt = _pyplot()
        return self._plt

    def table(self, topic, fields):
        key = (topic, tuple(fields))
        if key not in self._cache:
            self._cache[key] = read_table(self.record_dir, topic, fields)
        return self._cache[key]

    def line(self, ax, t, y, **kw):
        td, yd = decimate(t, y, self.max_points)
        ax.plot(td, yd, **kw)

    def save_single(self, fig, ax, ylabel, title, name):
        """Labels, grid and legend of a one-panel time plot, then saves it."""
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{title} - {self.title}")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best")
        self.save(fig, name)

    def save_panels(self, fig, axes, title, name):
        """Grid and legend on every panel of a stacked time plot, the time axis below, the title on
        top, then saves it."""
        for ax in axes:
            ax.grid(True, alpha=0.3)
            ax.legend(loc="best", fontsize="small")
        axes[-1].set_xlabel("time [s]")
        axes[0].set_title(f"{title} - {self.title}")
        self.save(fig, name)

    def save(self, fig, name):
        os.makedirs(self.plot_dir, exist_ok=True)
        path = os.path.join(self.plot_dir, name)
        fig.savefig(path, dpi=self.dpi)
        self.plt.close(fig)
        self.written.append(path)

    def frequency(self):
        grid = self.table("grid_frequency", ["f_hz"])
        meter = self.table("meter_sample", ["p_mw", "f_hz"])
        fig, (ax,) = _panels(self.plt, 1)
        drawn = False
        if grid is not None and grid.has("f_hz"):
            ids = grid.ids()
            bus = HPP_ID if HPP_ID in ids else ids[0]
            if bus != HPP_ID:
                note(f"grid_frequency has no id 0, plotting id {bus}")
            self.line(ax, *grid.series(bus, "f_hz"), label="grid frequency", color="C0")
            drawn = True
        if meter is not None and meter.has("f_hz") and HPP_ID in meter.ids():
            self.line(ax, *meter.series(HPP_ID, "f_hz"), label="HPP PoC meter", color="C1",
                      linestyle="--")
            drawn = True
        elif meter is not None:
            note("meter_sample has no HPP (id 0) frequency")
        if not drawn:
            note("frequency.png skipped: no frequency data")
            self.plt.close(fig)
            return
        ax.axhline(F_FCR_HZ, color="0.4", linestyle=":", label=f"{F_FCR_HZ} Hz")
        ax.axhline(F_FFR_HZ, color="C3", linestyle=":", label=f"{F_FFR_HZ} Hz (FFR)")
        self.save_single(fig, ax, "frequency [Hz]", "Frequency", "frequency.png")

    def hpp_power(self):
        meter = self.table("meter_sample", ["p_mw", "f_hz"])
        diag = self.table("plant_diagnostics", ["y_d_hat_mw", "p_ref_mw"])
        fig, (ax,) = _panels(self.plt, 1)
        drawn = False
        if meter is not None and meter.has("p_mw") and HPP_ID in meter.ids():
            self.line(ax, *meter.series(HPP_ID, "p_mw"), label="HPP PoC power", color="C0")
            drawn = True
        else:
            note("hpp_power: no HPP PoC power (meter_sample id 0)")
        if diag is not None and diag.has("p_ref_mw") and HPP_ID in diag.ids():
            self.line(ax, *diag.series(HPP_ID, "p_ref_mw"), label="HPPC reference", color="C1",
                      linestyle="--")
            drawn = True
        else:
            note("hpp_power: no HPPC reference (plant_diagnostics id 0)")
        if not drawn:
            note("hpp_power.png skipped")
            self.plt.close(fig)
            return
        self.save_single(fig, ax, "active power [MW]", "HPP power at the PoC", "hpp_power.png")

    def plant_power(self):
        meter = self.table("meter_sample", ["p_mw", "f_hz"])
        ref = self.table("plant_reference", ["p_ref_mw"])
        diag = self.table("plant_diagnostics", ["y_d_hat_mw", "p_ref_mw"])
        sources = [(meter, "p_mw", "PoC power", "-"),
                   (ref, "p_ref_mw", "HPPC reference P*", "--"),
                   (diag, "p_ref_mw", "compensated reference", ":")]
        plants = [p for p in PLANT_IDS
                  if any(tab is not None and tab.has(field) and p in tab.ids()
                         for tab, field, _, _ in sources)]
        if not plants:
            note("plant_power.png skipped: no plant (id 1..3) in meter_sample / plant_reference")
            return
        fig, axes = _panels(self.plt, len(plants))
        for ax, plant in zip(axes, plants):
            for k, (tab, field, label, style) in enumerate(sources):
                if tab is not None and tab.has(field) and plant in tab.ids():
                    self.line(ax, *tab.series(plant, field), label=label, linestyle=style,
                              color=f"C{k}")
            ax.set_ylabel(f"{PLANT_NAMES[plant]} power [MW]")
        self.save_panels(fig, axes, "Plant power at the PoC", "plant_power.png")

    def _assets_by_plant(self, table, field):
        """{plant: [(t, y) of each asset]} for asset ids >= 1000."""
        out = {}
        for asset in table.ids():
            if asset < 1000:
                continue
            out.setdefault(asset // 1000, []).append(table.series(asset, field))
        return out

    def frob(self):
        diag = self.table("plant_diagnostics", ["y_d_hat_mw", "p_ref_mw"])
        assets = self.table("asset_diagnostics", ["p_d_mw", "p_ffr_mw", "p_fcr_mw"])
        if diag is None or not diag.has("y_d_hat_mw"):
            note("frob.png skipped: no plant_diagnostics y_d_hat_mw")
            return
        truth_by_plant = {}
        if assets is not None and assets.has("p_d_mw"):
            truth_by_plant = self._assets_by_plant(assets, "p_d_mw")
        else:
            note("frob: no asset_diagnostics p_d_mw, plotting estimates only")
        panels = [p for p in PLANT_IDS if p in diag.ids()]
        if HPP_ID in diag.ids():
            panels.append(HPP_ID)
        if not panels:
            note("frob.png skipped: no controller ids in plant_diagnostics")
            return
        fig, axes = _panels(self.plt, len(panels), suptitle=True)
        for ax, unit in zip(axes, panels):
            t_est, y_est = diag.series(unit, "y_d_hat_mw")
            name = "HPPC" if unit == HPP_ID else PLANT_NAMES[unit]
            if unit == HPP_ID:
                members = [s for lst in truth_by_plant.values() for s in lst]
            else:
                members = truth_by_plant.get(unit, [])
            heading = f"{name}"
            if members:
                t_true, y_true = zoh_sum(members)
                self.line(ax, t_true, y_true, label="sum of assets' P_d (ground truth)",
                          color="C0")
                heading += f": RMSE {rmse(t_est, y_est, t_true, y_true):.3f} MW"
            elif truth_by_plant:
                note(f"frob: no asset diagnostics for {name}")
            self.line(ax, t_est, y_est, label="FROB estimate y_d_hat", color="C1",
                      linestyle="--")
            ax.set_ylabel(f"{name} FC power [MW]")
            ax.set_title(heading, fontsize="medium")
            ax.grid(True, alpha=0.3)
            ax.legend(loc="best", fontsize="small")
        axes[-1].set_xlabel("time [s]")
        fig.suptitle(f"FROB estimate vs ground truth - {self.title}")
        self.save(fig, "frob.png")

    def asset_fc(self):
        assets = self.table("asset_diagnostics", ["p_d_mw", "p_ffr_mw", "p_fcr_mw"])
        if assets is None or not (assets.has("p_ffr_mw") or assets.has("p_fcr_mw")):
            note("asset_fc.png skipped: no asset_diagnostics p_ffr_mw / p_fcr_mw")
            return
        fields = [f for f in ("p_ffr_mw", "p_fcr_mw") if assets.has(f)]
        per_field = {f: self._assets_by_plant(assets, f) for f in fields}
        plants = sorted(set().union(*[set(d) for d in per_field.values()]))
        if not plants:
            note("asset_fc.png skipped: no asset ids (>= 1000) in asset_diagnostics")
            return
        fig, axes = _panels(self.plt, len(plants))
        labels = {"p_ffr_mw": "sum P_FFR", "p_fcr_mw": "sum P_FCR"}
        for ax, plant in zip(axes, plants):
            for k, field in enumerate(fields):
                members = per_field[field].get(plant, [])
                if members:
                    self.line(ax, *zoh_sum(members), label=labels[field], color=f"C{k}")
            name = PLANT_NAMES.get(plant, f"plant {plant}")
            ax.set_ylabel(f"{name} [MW]")
        self.save_panels(fig, axes, "Asset FFR and FCR per plant", "asset_fc.png")

    def all(self):
        if not os.path.isdir(self.record_dir):
            note(f"{self.record_dir} missing: nothing to plot")
            return
        for step in (self.frequency, self.hpp_power, self.plant_power, self.frob, self.asset_fc):
            step()


def compare(run_dirs, labels, out_path, max_points, dpi=100):
    plt = _pyplot()
    fig, (ax_f, ax_p) = _panels(plt, 2)
    drawn = 0
    for k, (run_dir, label) in enumerate(zip(run_dirs, labels)):
        record_dir = os.path.join(run_dir, "record")
        color = f"C{k % 10}"
        grid = read_table(record_dir, "grid_frequency", ["f_hz"])
        if grid is not None and grid.has("f_hz"):
            ids = grid.ids()
            t, y = grid.series(HPP_ID if HPP_ID in ids else ids[0], "f_hz")
            ax_f.plot(*decimate(t, y, max_points), label=label, color=color)
            drawn += 1
        else:
            note(f"{run_dir}: no grid frequency")
        meter = read_table(record_dir, "meter_sample", ["p_mw"])
        if meter is not None and meter.has("p_mw") and HPP_ID in meter.ids():
            t, y = meter.series(HPP_ID, "p_mw")
            ax_p.plot(*decimate(t, y, max_points), label=label, color=color)
            drawn += 1
        else:
            note(f"{run_dir}: no HPP PoC power")
    if drawn == 0:
        plt.close(fig)
        note("compare: nothing to plot")
        return None
    ax_f.axhline(F_FCR_HZ, color="0.4", linestyle=":")
    ax_f.axhline(F_FFR_HZ, color="C3", linestyle=":")
    ax_f.set_ylabel("grid frequency [Hz]")
    ax_f.set_title("Run comparison")
    ax_p.set_ylabel("HPP PoC power [MW]")
    ax_p.set_xlabel("time [s]")
    for ax in (ax_f, ax_p):
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    parent = os.path.dirname(os.path.abspath(out_path))
    os.makedirs(parent, exist_ok=True)
    fig.savefig(out_path, dpi=dpi)
    plt.close(fig)
    return out_path


def main(argv=None):
    parser = argparse.ArgumentParser(description="Plot an HPP emulator run record.")
    parser.add_argument("run_dir", nargs="?", help="run folder (holds record/ and summary.json)")
    parser.add_argument("--compare", nargs="+", metavar="RUN_DIR",
                        help="overlay frequency and HPP power of these runs in one PNG")
    parser.add_argument("--label", nargs="+", action="extend", default=[],
                        help="legend labels of the --compare runs, in order")
    parser.add_argument("--out", default="compare.png", help="output PNG of --compare")
    parser.add_argument("--max-points", type=int, default=DEFAULT_MAX_POINTS,
                        help="points per curve after min/max decimation")
    parser.add_argument("--dpi", type=int, default=100, help="resolution of the PNGs")
    args = parser.parse_args(argv)

    if args.compare:
        if args.run_dir:
            parser.error("give either RUN_DIR or --compare, not both")
        if args.label and len(args.label) != len(args.compare):
            parser.error(f"{len(args.label)} --label values for {len(args.compare)} runs")
        labels = args.label or [os.path.basename(os.path.normpath(r)) for r in args.compare]
        missing = [r for r in args.compare if not os.path.isdir(r)]
        for r in missing:
            note(f"run folder {r} missing, skipped")
        pairs = [(r, lab) for r, lab in zip(args.compare, labels) if r not in missing]
        out = compare([r for r, _ in pairs], [lab for _, lab in pairs], args.out,
                      args.max_points, args.dpi) if pairs else None
        if out is None:
            return 1
        print(out)
        return 0

    if not args.run_dir:
        parser.error("RUN_DIR is required (or --compare)")
    if not os.path.isdir(args.run_dir):
        print(f"plot_run: error: run folder {args.run_dir} does not exist", file=sys.stderr)
        return 2
    plotter = Plotter(args.run_dir, args.max_points, args.dpi)
    plotter.all()
    for path in plotter.written:
        print(path)
    return 0 if plotter.written else 1


if __name__ == "__main__":
    sys.exit(main())
