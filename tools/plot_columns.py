#!/usr/bin/python3
"""Plot columns of a whitespace table (lines starting with # are skipped) to a PNG.

  plot_columns.py table.txt out.png X Y [Y ...] [--xlabel L] [--ylabel L] [--xscale S]

X, Y are 1-based column numbers, optionally with a factor: 2*1e3 plots column 2 times 1000.
Needs python3-matplotlib (tools/setup-debian.sh installs it).
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def column(rows, spec):
    col, _, factor = spec.partition("*")
    f = float(factor) if factor else 1.0
    return [f * r[int(col) - 1] for r in rows]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("table")
    ap.add_argument("png")
    ap.add_argument("x")
    ap.add_argument("y", nargs="+")
    ap.add_argument("--xlabel", default=None)
    ap.add_argument("--ylabel", default=None)
    ap.add_argument("--labels", nargs="*", default=None)
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    rows = []
    with open(a.table) as f:
        for line in f:
            if line.strip() and not line.lstrip().startswith("#"):
                rows.append([float(w) for w in line.split()])
    fig, ax = plt.subplots(figsize=(6, 4), dpi=120)
    for k, y in enumerate(a.y):
        label = a.labels[k] if a.labels and k < len(a.labels) else f"column {y}"
        ax.plot(column(rows, a.x), column(rows, y), label=label)
    ax.set_xlabel(a.xlabel or f"column {a.x}")
    ax.set_ylabel(a.ylabel or "")
    if a.title:
        ax.set_title(a.title)
    if len(a.y) > 1:
        ax.legend()
    fig.tight_layout()
    fig.savefig(a.png)
    print(f"plot_columns: {len(rows)} rows -> {a.png}")


if __name__ == "__main__":
    main()
