#!/usr/bin/env python3
"""Plots raymarch_cluster_sim's predictions (CSV files) as efficiency against nodes, one panel a
CSV: python3 bench/plot-cluster.py OUT.png "TITLE=file.csv" ["TITLE=file.csv" ...]"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out, panels = sys.argv[1], [a.rsplit("=", 1) for a in sys.argv[2:]]
    fig, axes = plt.subplots(1, len(panels), figsize=(6.2 * len(panels), 4.4), squeeze=False)
    for ax, (title, path) in zip(axes[0], panels):
        series = {}
        for row in csv.DictReader(open(path)):
            if row["case"] == "4k-frame" and "InfiniBand" not in row["network"]:
                continue
            if row["case"] == "4k-frame" and row["strategy"] == "guided 64":
                continue
            label = ("frame-parallel 1080p sequence" if row["case"] != "4k-frame" else
                     f"4K, {row['strategy']}, {row['bytes_per_pixel']} B/px")
            series.setdefault(label, []).append((int(row["nodes"]), 100 * float(row["efficiency"])))
        for label, pts in series.items():
            xs, ys = zip(*pts)
            ax.plot(xs, ys, marker="o", label=label)
        ax.axhline(90, color="grey", linestyle=":", linewidth=1)
        ax.set_xscale("log", base=2)
        ax.set_xlabel("nodes")
        ax.set_ylabel("parallel efficiency (%)")
        ax.set_ylim(0, 105)
        ax.set_title(title, fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="lower left")
    fig.suptitle("Predicted cluster efficiency (HDR InfiniBand; raymarch_cluster_sim)", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
