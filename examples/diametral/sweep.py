#!/usr/bin/env python3
"""The crushing force of one grain against its number of cells and its disorder:
python3 sweep.py shapes.txt shapes.png (written by sweep.sh). Prints the mean and the range of
F_peak / (C_t d^2) per make and draws both against n_cl and lambda, every grain a point."""
import sys
from collections import defaultdict

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt

rows = [l.split() for l in open(sys.argv[1]) if l.strip() and not l.startswith('#')]
peaks = defaultdict(list)
for r in rows:
    peaks[(int(r[0]), float(r[1]))].append(float(r[3]))
for (ncl, lam), p in sorted(peaks.items()):
    print(f'n_cl {ncl:3d} lambda {lam:4.2f}: F_peak / (C_t d^2) mean {sum(p) / len(p):.3f}, '
          f'range {min(p):.3f}-{max(p):.3f} over {len(p)} grains')
fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), sharey=True)
for ax, vary, fixed, label in ((axes[0], 0, (1, 0.25), 'cells per grain $n_{cl}$ ($\\lambda$ = 0.25)'),
                               (axes[1], 1, (0, 10), 'disorder $\\lambda$ ($n_{cl}$ = 10)')):
    keep = {k: v for k, v in peaks.items() if k[fixed[0]] == fixed[1]}
    xs = sorted(keep)
    for k in xs:
        ax.plot([k[vary]] * len(keep[k]), keep[k], 'o', color='tab:blue', alpha=0.6)
    ax.plot([k[vary] for k in xs], [sum(keep[k]) / len(keep[k]) for k in xs], '-', color='tab:red', label='mean')
    ax.set_xlabel(label)
    ax.grid(alpha=0.3)
axes[0].set_ylabel('$F_{peak} / (C_t d^2)$')
axes[0].legend()
fig.suptitle('Diametral crushing force of one grain (d = 1 mm, C_t = C_s = 1 MPa)')
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
