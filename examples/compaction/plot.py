#!/usr/bin/env python3
"""Figures of one or more compaction runs (in.compaction), as the reference paper has them:

  plot.py out-folder [out-folder ...]     (one folder per run, e.g. one per eta)

writes, in the first folder: void_ratio.png (Fig. 3: e vs sigma_h / sigma_r, sigma_r = 1 MPa, and
vs sigma_h / eta; sigma_h the largest stress carried so far), sizes.png (Fig. 4:
h(d) at the strains reached among 0, 0.05, 0.1, 0.15, 0.18, with h*), breakage.png (Fig. 5:
B_r vs eps_h) and bonds.png (Fig. 6: l_t / N_b0 and l_s / N_b0 vs sigma_h / eta); prints the
final values of each run."""
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path) as f:
        lines = [l.strip() for l in f if l.strip() and not l.startswith("#")]
    names = lines[0].split(",")
    # a run that goes on from a restart file appends its header again, then rows from the
    # file's step: those after it replace the rows a run stopped later than its last restart
    # file had written; the file's step keeps the row of the run that wrote the file (the one
    # written again at the start has no sweeps or coordination yet)
    rows, resumed = [], False
    for l in lines[1:]:
        if l == lines[0]:
            resumed = True
            continue
        r = [float(x) for x in l.split(",")]
        if resumed:
            resumed = False
            rows = [x for x in rows if x[0] <= r[0]]
            if rows and rows[-1][0] == r[0]:
                continue
        rows.append(r)
    return {n: [r[k] for r in rows] for k, n in enumerate(names)}


def running_max(values):
    out, m = [], 0.0
    for v in values:
        m = max(m, v)
        out.append(m)
    return out


def read_sizes(path):
    """(d, V) of every fragment of a dump local snapshot"""
    out = []
    with open(path) as f:
        lines = f.readlines()
    start = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ENTRIES")) + 1
    for l in lines[start:]:
        w = l.split()
        if len(w) >= 2:
            out.append((float(w[0]), float(w[1])))
    return out


def main(folders):
    runs = [(f, read_csv(os.path.join(f, "compaction.csv"))) for f in folders]
    first = folders[0]

    # the top wall's speed is capped: where grains collapse under it, the stress it measures
    # drops for a while; the curves use the largest stress carried so far, as an oedometer's
    # applied load
    for f, r in runs:
        r["carried"] = running_max(r["sigma_h"])
        eta = [s / x for s, x in zip(r["sigma_h"], r["sigma_h_over_eta"]) if x > 0]
        r["eta"] = eta[-1] if eta else 1e6
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
    for f, r in runs:
        name = os.path.basename(os.path.normpath(f))
        ax1.plot([s / 1e6 for s in r["carried"]], r["e"], label=name)
        ax2.plot([s / r["eta"] for s in r["carried"]], r["e"], label=name)
    ax1.set_xlabel("sigma_h / sigma_r (sigma_r = 1 MPa)")
    ax2.set_xlabel("sigma_h / eta")
    for ax in (ax1, ax2):
        ax.set_ylabel("void ratio e")
        ax.set_xscale("log")
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(first, "void_ratio.png"), dpi=120)

    fig, ax = plt.subplots()
    for f, r in runs:
        ax.plot(r["eps_h"], r["B_r"], label=os.path.basename(os.path.normpath(f)))
    ax.set_xlabel("eps_h")
    ax.set_ylabel("B_r")
    ax.legend()
    fig.savefig(os.path.join(first, "breakage.png"), dpi=120)

    fig, ax = plt.subplots()
    for f, r in runs:
        name = os.path.basename(os.path.normpath(f))
        carried = [x / r["eta"] for x in r["carried"]]
        ax.plot(carried, r["lt_over_Nb0"], "--", label=name + " tension")
        ax.plot(carried, r["ls_over_Nb0"], label=name + " shear")
    ax.set_xlabel("sigma_h / eta")
    ax.set_ylabel("bonds lost / N_b0")
    ax.legend()
    fig.savefig(os.path.join(first, "bonds.png"), dpi=120)

    # h(d) of the first run at the snapshot nearest each target strain
    r = runs[0][1]
    snaps = sorted(glob.glob(os.path.join(first, "sizes.*.txt")), key=lambda p: int(p.split(".")[-2]))
    fig, ax = plt.subplots()
    d_max = None
    for target in (0.0, 0.05, 0.1, 0.15, 0.18):
        best = None
        for p in snaps:
            step = int(p.split(".")[-2])
            k = min(range(len(r["step"])), key=lambda i: abs(r["step"][i] - step))
            if best is None or abs(r["eps_h"][k] - target) < abs(best[1] - target):
                best = (p, r["eps_h"][k])
        if best is None or (target > 0 and abs(best[1] - target) > 0.02):
            continue
        pieces = sorted(read_sizes(best[0]))
        total = sum(v for _, v in pieces)
        d_max = d_max or max(d for d, _ in pieces)
        acc, xs, ys = 0.0, [], []
        for d, v in pieces:
            acc += v
            xs.append(d / d_max)
            ys.append(acc / total)
        ax.step(xs, ys, where="post", label=f"eps_h = {best[1]:.3f}")
    if d_max:
        xs = [10 ** (-2 + 2 * k / 100) for k in range(101)]
        ax.plot(xs, [x ** 0.4 for x in xs], "k:", label="h* = (d/d_max)^0.4")
    ax.set_xscale("log")
    ax.set_xlabel("d / d_max")
    ax.set_ylabel("h(d)")
    ax.legend()
    fig.savefig(os.path.join(first, "sizes.png"), dpi=120)

    for f, r in runs:
        loaded = [i for s, i in zip(r["sigma_h_over_eta"], r.get("inertial", [])) if s > 0.01]
        # the first row where each holds (None: none)
        rows = range(len(r["step"]))
        lost = next((k for k in rows if r["lt_over_Nb0"][k] + r["ls_over_Nb0"][k] > 0), None)
        half = next((k for k in rows if r["carried"][k] >= 0.5 * r["eta"]), None)
        strained = next((k for k in rows if r["eps_h"][k] >= 0.05), None)
        print(f"{f}: {len(r['step'])} rows; largest sigma_h/eta {r['carried'][-1] / r['eta']:.3f} (final "
              f"{r['sigma_h_over_eta'][-1]:.3f}), eps_h {r['eps_h'][-1]:.4f}, e {r['e'][-1]:.4f} (from "
              f"{r['e'][0]:.4f}), B_r {r['B_r'][-1]:.4f}, l_t/N_b0 {r['lt_over_Nb0'][-1]:.4f}, l_s/N_b0 "
              f"{r['ls_over_Nb0'][-1]:.4f}, fragments {int(r['fragments'][-1])}"
              # row 0 is written before the loading's first step: no contact solved yet
              + (f", coordination {r['coordination'][min(1, len(r['step']) - 1)]:.2f} -> {r['coordination'][-1]:.2f}"
                 if "coordination" in r else "")
              + (f", largest inertial number while the wall carries more than 0.01 eta {max(loaded):.2e}"
                 if loaded else "")
              # the rows are every `every` steps: the first loss and the sweeps are those sampled
              + (f"; first bond lost by sigma_h/eta {r['carried'][lost] / r['eta']:.3f}" if lost is not None else "")
              + (f"; B_r {r['B_r'][half]:.4f} at 0.5 eta" if half is not None else "")
              + (f", {r['B_r'][strained]:.4f} at eps_h 0.05" if strained is not None else "")
              + f"; mean sweeps per step {sum(r['sweeps']) / len(r['sweeps']):.0f} (sampled rows)")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
