#!/usr/bin/env python3
"""Plots for a pointing-bench output directory: error vs time and a centroid scatter like the paper's
figures (centroid shifts of each camera frame), one PNG pair per scenario/side.

usage: plot_report.py OUT_DIR
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in (rows[0].keys() if rows else [])}


def side_dirs(out):
    for root, _dirs, files in os.walk(out):
        if "truth.csv" in files:
            yield root


def plot_side(d, out):
    truth = read_csv(os.path.join(d, "truth.csv"))
    if not truth:
        return
    label = os.path.relpath(d, out).replace(os.sep, "-")
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(truth["t_s"], truth["error_deg"], lw=0.8)
    ax.axhline(0.5, color="g", ls="--", lw=0.8, label="0.5°")
    ax.axhline(5.0, color="r", ls="--", lw=0.8, label="star camera field (5° radius)")
    ax.set_yscale("log")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("pointing error [deg]")
    ax.set_title(f"{label}: boresight vs true target")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"error_{label}.png"), dpi=110)
    plt.close(fig)

    cpath = os.path.join(d, "centroids.csv")
    cent = read_csv(cpath) if os.path.exists(cpath) else {}
    if cent and cent.get("x_deg"):
        x0, y0 = cent["x_deg"][0], cent["y_deg"][0]
        fig, ax = plt.subplots(figsize=(4.5, 4.5))
        ax.plot([x - x0 for x in cent["x_deg"]], [y - y0 for y in cent["y_deg"]], "+", ms=6)
        ax.plot([0], [0], "rx", ms=9, label="first frame")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("centroid shift, azimuth direction [deg]")
        ax.set_ylabel("centroid shift, elevation direction [deg]")
        ax.set_title(f"{label}: camera centroids")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"centroids_{label}.png"), dpi=110)
        plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    out = sys.argv[1]
    for d in side_dirs(out):
        plot_side(d, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
