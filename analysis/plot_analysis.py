#!/usr/bin/python3
"""Plots of an hpp_analyze output folder (paper Figs. 14 and 19).

Usage:
  /usr/bin/python3 analysis/plot_analysis.py OUT_DIR [--orders none,n1,n2,n3]
      reads OUT_DIR/analysis.json and, for every analysed loop, OUT_DIR/<loop>/bode_gpdy.csv,
      bode_gny.csv and robust.csv; writes into OUT_DIR/<loop>/:
        fig14_bode.png    Bode plots (magnitude and phase) of G_Pdy (with C_A2 G_A dashed) and
                          G_ny for no FROB and the filter orders given (default: none, n1, n2, n3)
        fig19_robust.png  (a) parameter uncertainty: |M1| of the all-lower / all-upper parameter
                          sets, the bound |W1| and |1 + 1/L| of the Algorithm 1 choice;
                          (b) delay: |M2| at T2, |W2| over [T1, T2] and |1 + 1/L| of the choice
        sampled_vs_continuous.png  |L|, arg L and the acceptance |G_Pdy/G_pd| of the continuous
                          and the sampled-data loop (bode_l.csv, bode_discrete.csv), no FROB and
                          the scenario's filter
Frequencies on the x axes in rad/s. Missing files or columns are skipped with a note on stderr.
Exit status: 0 when at least one PNG was written, 1 when none could be, 2 on usage errors.
Runs on Debian's python3 with python3-matplotlib (no numpy or pandas needed).
"""

import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError("empty file")
    header = rows[0]
    cols = {h: [] for h in header}
    for r in rows[1:]:
        for h, v in zip(header, r):
            cols[h].append(float(v) if v != "" else float("nan"))
    return cols


def label_of(tag):
    return "no FROB" if tag == "none" else ("n = " + tag[1:] if tag.startswith("n") else tag)


def plot_bode(loop_dir, name, tags):
    pdy = read_csv(os.path.join(loop_dir, "bode_gpdy.csv"))
    ny = read_csv(os.path.join(loop_dir, "bode_gny.csv"))
    w = pdy["omega_rad_s"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for tag in tags:
        for col, data, key in ((0, pdy, "gpdy"), (1, ny, "gny")):
            m = data.get(f"{key}_mag_db_{tag}")
            p = data.get(f"{key}_phase_deg_{tag}")
            if m is None:
                print(f"plot_analysis: {name}: no column {key}_mag_db_{tag}", file=sys.stderr)
                continue
            ax[0][col].semilogx(w, m, label=label_of(tag))
            ax[1][col].semilogx(w, p, label=label_of(tag))
    if "gpd_mag_db" in pdy:
        ax[0][0].semilogx(w, pdy["gpd_mag_db"], "k--", lw=1, label="C_A2 G_A (ideal acceptance)")
    ax[0][0].set_title(f"{name}: G_Pdy (FC command -> output)")
    ax[0][1].set_title(f"{name}: G_ny (measurement noise -> output)")
    for col in (0, 1):
        ax[0][col].set_ylabel("magnitude [dB]")
        ax[1][col].set_ylabel("phase [deg]")
        ax[1][col].set_xlabel("omega [rad/s]")
        for r in (0, 1):
            ax[r][col].grid(True, which="both", alpha=0.3)
        ax[0][col].legend(fontsize=8)
    ax[0][0].set_ylim(bottom=max(ax[0][0].get_ylim()[0], -80))
    ax[0][1].set_ylim(bottom=max(ax[0][1].get_ylim()[0], -120))
    fig.tight_layout()
    out = os.path.join(loop_dir, "fig14_bode.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def plot_robust(loop_dir, name, loop_json, chosen_tag):
    r = read_csv(os.path.join(loop_dir, "robust.csv"))
    w = r["omega_rad_s"]
    bound = r.get(f"one_plus_inv_l_mag_db_{chosen_tag}")
    bound_none = r.get("one_plus_inv_l_mag_db_none")
    m2 = loop_json.get("m2", {})
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.8), sharey=True)
    ax[0].semilogx(w, r["m1_lower_mag_db"], lw=1, label="|M1|, all-lower set")
    ax[0].semilogx(w, r["m1_upper_mag_db"], lw=1, label="|M1|, all-upper set")
    ax[0].semilogx(w, r["w1_mag_db"], "k", lw=2, label="|W1| (max over the sampled sets)")
    ax[0].set_title(f"{name}: parameter uncertainty")
    ax[1].semilogx(w, r["m2_t2_mag_db"], lw=1, label=f"|M2|, T = {m2.get('t2_s', '?')} s")
    ax[1].semilogx(w, r["w2_mag_db"], "k", lw=2,
                   label=f"|W2|, T in [{m2.get('t1_s', '?')}, {m2.get('t2_s', '?')}] s")
    ax[1].set_title(f"{name}: communication delay")
    for a in ax:
        if bound is not None:
            a.semilogx(w, bound, "r", lw=2, label=f"|1 + 1/L|, {label_of(chosen_tag)}")
        if bound_none is not None and chosen_tag != "none":
            a.semilogx(w, bound_none, "r:", lw=1.5, label="|1 + 1/L|, no FROB")
        a.set_xlabel("omega [rad/s]")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
        a.set_ylim(-80, 120)
    ax[0].set_ylabel("magnitude [dB]")
    fig.tight_layout()
    out = os.path.join(loop_dir, "fig19_robust.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def plot_sampled(loop_dir, name, loop_json):
    """Continuous against sampled-data loop (issue #13): |L| and arg L without FROB and with the
    scenario's filter, and the acceptance |G_Pdy / G_pd| in dB, up to pi/T."""
    lc = read_csv(os.path.join(loop_dir, "bode_l.csv"))
    ld = read_csv(os.path.join(loop_dir, "bode_discrete.csv"))
    pdy = read_csv(os.path.join(loop_dir, "bode_gpdy.csv"))
    nyq = 3.141592653589793 / loop_json.get("period_s", 0.1)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    for tag, style in (("none", "C0"), ("scenario", "C3")):
        lab = label_of(tag)
        if f"l_mag_db_{tag}" in lc:
            ax[0].semilogx(lc["omega_rad_s"], lc[f"l_mag_db_{tag}"], style, lw=1, label=f"{lab}, continuous")
            ax[1].semilogx(lc["omega_rad_s"], lc[f"l_phase_deg_{tag}"], style, lw=1, label=f"{lab}, continuous")
        if ld.get(f"l_mag_db_{tag}"):
            ax[0].semilogx(ld["omega_rad_s"], ld[f"l_mag_db_{tag}"], style + "--", lw=1.5, label=f"{lab}, sampled")
            ax[1].semilogx(ld["omega_rad_s"], ld[f"l_phase_deg_{tag}"], style + "--", lw=1.5, label=f"{lab}, sampled")
        if f"gpdy_mag_db_{tag}" in pdy:
            acc = [a - b for a, b in zip(pdy[f"gpdy_mag_db_{tag}"], pdy["gpd_mag_db"])]
            ax[2].semilogx(pdy["omega_rad_s"], acc, style, lw=1, label=f"{lab}, continuous")
        if ld.get(f"acceptance_mag_db_{tag}"):
            ax[2].semilogx(ld["omega_rad_s"], ld[f"acceptance_mag_db_{tag}"], style + "--", lw=1.5,
                           label=f"{lab}, sampled")
    ax[0].set_title(f"{name}: |L|")
    ax[1].set_title(f"{name}: arg L (sampled: wrapped)")
    ax[2].set_title(f"{name}: acceptance |G_Pdy / G_pd|")
    ax[0].set_ylabel("magnitude [dB]")
    ax[1].set_ylabel("phase [deg]")
    ax[2].set_ylim(-30, 10)
    for a in ax:
        a.axvline(nyq, color="k", lw=0.8, ls=":")
        a.set_xlabel("omega [rad/s] (dotted: pi/T)")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    out = os.path.join(loop_dir, "sampled_vs_continuous.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main():
    ap = argparse.ArgumentParser(description="Plots of an hpp_analyze output folder (Figs. 14, 19).")
    ap.add_argument("out_dir")
    ap.add_argument("--orders", default="none,n1,n2,n3", help="filter tags for the Bode plots")
    args = ap.parse_args()
    summary_path = os.path.join(args.out_dir, "analysis.json")
    try:
        with open(summary_path) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        print(f"plot_analysis: cannot read {summary_path}: {e}", file=sys.stderr)
        return 2
    tags = [t for t in args.orders.split(",") if t]
    written = 0
    for loop in summary.get("loops", []):
        name = loop.get("name", "?")
        loop_dir = os.path.join(args.out_dir, name)
        chosen = loop.get("algorithm1", {}).get("order", 3)
        chosen_tag = "none" if chosen == 0 else f"n{chosen}"
        for fn in (lambda: plot_bode(loop_dir, name.upper(), tags),
                   lambda: plot_robust(loop_dir, name.upper(), loop, chosen_tag),
                   lambda: plot_sampled(loop_dir, name.upper(), loop)):
            try:
                print(fn())
                written += 1
            except (OSError, ValueError, KeyError) as e:
                print(f"plot_analysis: {name}: skipped a plot: {e}", file=sys.stderr)
    return 0 if written else 1


if __name__ == "__main__":
    sys.exit(main())
