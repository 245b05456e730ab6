#!/usr/bin/python3
"""Report of one study folder written by `hpp_launch STUDY.yaml` (or `--sweep`).

Usage:
  /usr/bin/python3 launch/study_report.py STUDY_DIR [--window-s 40]

Reads STUDY_DIR/study.json (the cases, their variables and table rows, the paper's numbers) and
each case's record (cases/*/record/meter_sample.csv.gz, or .csv when written plain) and writes:
  STUDY_DIR/plots/overlay_<panel>.png  one figure per value of the LAST variable; in it, one line
                                       per combination of the other variables: HPP PoC frequency
                                       (top) and the power of the study's deviation meter
                                       (bottom), from 2 s before the first event on
  STUDY_DIR/report.md                  title, how it was run, metric definitions, the table, the
                                       paper's numbers beside ours, the plots
Runs on Debian's python3 with python3-matplotlib (not the pyenv python3 on PATH).
Exit status 0 when the report was written, 1 when the study folder is unusable.
"""

import argparse
import csv
import gzip
import json
import os
import sys

METER_IDS = {"hpp": 0, "wpp": 1, "spp": 2, "ess": 3}


def read_meter(case_dir, meter_id):
    path = os.path.join(case_dir, "record", "meter_sample.csv")
    if os.path.isfile(path + ".gz"):
        path += ".gz"
    t, p, f = [], [], []
    try:
        with (gzip.open(path, "rt", newline="") if path.endswith(".gz") else open(path, newline="")) as fh:
            for row in csv.DictReader(fh):
                if int(row["id"]) != meter_id:
                    continue
                t.append(float(row["t_s"]))
                p.append(float(row["p_mw"]))
                f.append(float(row["f_hz"]))
    except (OSError, EOFError, KeyError, ValueError) as e:
        print(f"study_report: {path}: {e}", file=sys.stderr)
    return t, p, f


def fmt(v):
    if v is None:
        return "n/a"
    if isinstance(v, bool):
        return "pass" if v else "FAIL"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study_dir")
    ap.add_argument("--window-s", type=float, default=40.0, help="seconds plotted after the event")
    args = ap.parse_args()
    try:
        with open(os.path.join(args.study_dir, "study.json")) as fh:
            study = json.load(fh)
    except (OSError, ValueError) as e:
        print(f"study_report: {e}", file=sys.stderr)
        return 1

    variables = [v["name"] for v in study["variables"]]
    cases = study["cases"]
    meter = study.get("deviation_meter", "hpp")
    plots = []
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"study_report: no matplotlib ({e}); the report has no plots", file=sys.stderr)
        plt = None

    if plt is not None:
        os.makedirs(os.path.join(args.study_dir, "plots"), exist_ok=True)
        panel_var = variables[-1]
        line_vars = variables[:-1]
        panels = []
        for c in cases:
            v = c["values"][panel_var]
            if v not in panels:
                panels.append(v)
        for panel in panels:
            fig, (ax_f, ax_p) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
            for c in cases:
                if c["values"][panel_var] != panel:
                    continue
                row = c.get("row") or {}
                t_event = None
                summary_path = os.path.join(args.study_dir, c["folder"], "summary.json")
                try:
                    with open(summary_path) as fh:
                        t_event = json.load(fh).get("event_t_s")
                except (OSError, ValueError):
                    pass
                t0 = (t_event - 2.0) if t_event is not None and t_event >= 0 else 0.0
                t1 = t0 + 2.0 + args.window_s
                case_dir = os.path.join(args.study_dir, c["folder"])
                t, _, f = read_meter(case_dir, 0)
                tm, pm, _ = read_meter(case_dir, METER_IDS[meter])
                label = ", ".join(f"{k}={c['values'][k]}" for k in line_vars) or c["folder"]
                if row.get("rise_time_s") is not None:
                    label += f" (rise {row['rise_time_s']:.2f} s)"
                sel = [i for i, x in enumerate(t) if t0 <= x <= t1]
                ax_f.plot([t[i] for i in sel], [f[i] for i in sel], label=label)
                sel = [i for i, x in enumerate(tm) if t0 <= x <= t1]
                ax_p.plot([tm[i] for i in sel], [pm[i] for i in sel], label=label)
            ax_f.set_ylabel("HPP PoC frequency [Hz]")
            ax_p.set_ylabel(f"{meter.upper()} PoC power [MW]")
            ax_p.set_xlabel("time [s]")
            ax_f.grid(True, alpha=0.3)
            ax_p.grid(True, alpha=0.3)
            ax_p.legend(fontsize=8)
            fig.suptitle(f"{study['title']}\n{panel_var} = {panel}", fontsize=10)
            fig.tight_layout()
            name = "overlay_" + "".join(ch if ch.isalnum() or ch in ".-" else "_" for ch in f"{panel_var}={panel}") + ".png"
            fig.savefig(os.path.join(args.study_dir, "plots", name), dpi=110)
            plt.close(fig)
            plots.append(("plots/" + name, f"{panel_var} = {panel}"))

    lines = [f"# {study['title']}", ""]
    lines.append(f"Study `{study['name']}`: {len(cases)} cases of `{study['scenario']}`"
                 + (f" (from `{study['source']}`)" if study.get("source") else "") + ".")
    if study.get("set"):
        lines.append("Common overrides: " + ", ".join(f"`{s}`" for s in study["set"]) + ".")
    for v in study["variables"]:
        shown = v["labels"] if v.get("labels") else v["values"]
        lines.append(f"- `{v['name']}`: {', '.join(map(str, shown))} (sets {', '.join('`' + s + '`' for s in v['sets'])})")
    if study.get("reference"):
        ref = ", ".join(f"{k}={v}" for k, v in study["reference"].items())
        lines.append("")
        lines.append(f"Deviation columns compare each case with the case where {ref} (same other "
                     f"values), on the {meter.upper()} PoC power from the first event on: "
                     "deviation_rms_mw = RMS of the difference, deviation_max_mw = its largest magnitude.")
    # Metric definitions from the first case's summary.
    for c in cases:
        try:
            with open(os.path.join(args.study_dir, c["folder"], "summary.json")) as fh:
                defs = json.load(fh).get("definitions", {})
        except (OSError, ValueError):
            continue
        if defs:
            lines += ["", "## Metric definitions", ""]
            for k, v in defs.items():
                lines.append(f"- `{k}`: {v if isinstance(v, str) else json.dumps(v)}")
            break
    lines += ["", "## Results", ""]
    try:
        with open(os.path.join(args.study_dir, "table.md")) as fh:
            lines.append(fh.read().rstrip())
    except OSError:
        lines.append("(table.md missing)")
    paper = study.get("paper")
    if paper:
        metric = paper["metric"]
        lines += ["", f"## Beside the paper ({paper.get('source', '')}, metric `{metric}`)", ""]
        lines.append("| " + " | ".join(variables) + f" | paper | ours | ours − paper |")
        lines.append("|" + "---|" * (len(variables) + 3))
        for pr in paper["rows"]:
            match = None
            for c in cases:
                if all(str(c["values"].get(k)) == str(v) for k, v in pr["variables"].items()):
                    match = c
                    break
            ours = (match.get("row") or {}).get(metric) if match else None
            diff = f"{ours - pr['value']:+.3g}" if isinstance(ours, (int, float)) else "n/a"
            cells = [str(pr["variables"].get(k, "")) for k in variables]
            lines.append("| " + " | ".join(cells) + f" | {pr['value']:g} | {fmt(ours)} | {diff} |")
    if plots:
        lines += ["", "## Plots", ""]
        for path, caption in plots:
            lines.append(f"![{caption}]({path})")
            lines.append("")
    with open(os.path.join(args.study_dir, "report.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
