#!/usr/bin/env python3
"""Fig. 8 of Bonneel et al. 2009 for docs/appearance.md: the distance delta
of a held-out photo to renders in which one parameter varies around the
estimate (the others fixed), from the CSV of `appearance_table --csv`.

    plot_appearance_sensitivity.py CURVES.csv OUT.png
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(path, out):
    curves = defaultdict(list)
    estimate = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            curves[row["parameter"]].append((float(row["value"]), float(row["delta"])))
            estimate[row["parameter"]] = float(row["estimate"])
    fig, axes = plt.subplots(2, 3, figsize=(10, 5.5), sharey=True)
    for ax, (name, points) in zip(axes.flat, curves.items()):
        points.sort()
        xs, ys = zip(*points)
        ax.plot(xs, ys, "-o", ms=3)
        ax.axvline(estimate[name], color="tab:red", lw=1, ls="--", label="estimate")
        ax.set_title(name)
        ax.set_xlabel("value")
    for ax in axes[:, 0]:
        ax.set_ylabel("delta (EMD to the photo)")
    axes.flat[0].legend()
    fig.suptitle("Distance to a held-out photo as one parameter varies (Bonneel et al. 2009, Fig. 8)")
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
