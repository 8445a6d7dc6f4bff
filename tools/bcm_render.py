#!/usr/bin/python3
"""Render a BCM cell file written by `dump ... bcm/vtk` (legacy VTK polydata) to a PNG.

  bcm_render.py cells.vtk out.png [--explode F] [--grain ID] [--view ELEV AZIM] [--title T]
                [--colour cell|grain|fragment]

--explode F moves every cell away from its grain's centre by F times its offset, so that the
cells of a grain can be seen (an exploded view, as Fig. 1 of the reference paper). Cells are
coloured one by one, or by grain, or by fragment (a file written with `fragment c_ID`, Fig. 2); needs python3-matplotlib (tools/setup-debian.sh installs it).
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402


def read_vtk(path):
    """points, polygons (lists of point indices) and the per-polygon scalar fields"""
    with open(path) as f:
        words = f.read().split()
    i = words.index("POINTS")
    n = int(words[i + 1])
    pts = [tuple(float(w) for w in words[i + 3 + 3 * k:i + 6 + 3 * k]) for k in range(n)]
    i = words.index("POLYGONS")
    npoly = int(words[i + 1])
    k = i + 3
    polys = []
    for _ in range(npoly):
        m = int(words[k])
        polys.append([int(w) for w in words[k + 1:k + 1 + m]])
        k += 1 + m
    fields = {}
    while k < len(words):
        if words[k] == "SCALARS":
            name = words[k + 1]
            k += 6  # SCALARS name int 1 LOOKUP_TABLE default
            fields[name] = [int(w) for w in words[k:k + npoly]]
            k += npoly
        else:
            k += 1
    return pts, polys, fields


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("vtk")
    ap.add_argument("png")
    ap.add_argument("--explode", type=float, default=0.0)
    ap.add_argument("--grain", type=int, default=None)
    ap.add_argument("--view", type=float, nargs=2, default=(22.0, 35.0))
    ap.add_argument("--title", default=None)
    ap.add_argument("--colour", choices=("cell", "grain", "fragment"), default="cell")
    a = ap.parse_args()

    pts, polys, fields = read_vtk(a.vtk)
    cell, grain = fields["id"], fields["grain"]
    key = "id" if a.colour == "cell" else a.colour
    if key not in fields:
        sys.exit(f"bcm_render: {a.vtk} has no field '{key}' (dump bcm/vtk ... fragment c_ID writes it)")
    # neighbouring IDs (a grain's cells, its fragments' lowest IDs) get distinct colours
    rank = {v: k for k, v in enumerate(sorted(set(fields[key])))}
    colour_by = [(rank[v] * 7) % 20 for v in fields[key]]
    keep = [p for p in range(len(polys)) if a.grain is None or grain[p] == a.grain]
    if not keep:
        sys.exit(f"bcm_render: no cell of grain {a.grain} in {a.vtk}")

    # centres: of each cell (mean of its polygons' points) and of each grain (mean of its cells)
    def mean(ids):
        s = [0.0, 0.0, 0.0]
        for i in ids:
            for d in range(3):
                s[d] += pts[i][d]
        return [v / len(ids) for v in s]

    cell_pts = {}
    for p in keep:
        cell_pts.setdefault(cell[p], set()).update(polys[p])
    ccen = {c: mean(ids) for c, ids in cell_pts.items()}
    gcells = {}
    for p in keep:
        gcells.setdefault(grain[p], set()).add(cell[p])
    gcen = {g: [sum(ccen[c][d] for c in cs) / len(cs) for d in range(3)] for g, cs in gcells.items()}

    faces, colors = [], []
    cmap = plt.get_cmap("tab20")
    lo, hi = [1e300] * 3, [-1e300] * 3
    for p in keep:
        c, g = cell[p], grain[p]
        shift = [a.explode * (ccen[c][d] - gcen[g][d]) for d in range(3)]
        poly = [[pts[i][d] + shift[d] for d in range(3)] for i in polys[p]]
        for v in poly:
            lo = [min(lo[d], v[d]) for d in range(3)]
            hi = [max(hi[d], v[d]) for d in range(3)]
        faces.append(poly)
        colors.append(cmap(colour_by[p]))

    fig = plt.figure(figsize=(6, 6), dpi=120)
    ax = fig.add_subplot(projection="3d")
    ax.add_collection3d(Poly3DCollection(faces, facecolors=colors, edgecolors="k", linewidths=0.3, alpha=1.0))
    half = max(hi[d] - lo[d] for d in range(3)) / 2
    for d, setlim in enumerate((ax.set_xlim, ax.set_ylim, ax.set_zlim)):
        mid = (lo[d] + hi[d]) / 2
        setlim(mid - half, mid + half)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(*a.view)
    ax.set_axis_off()
    if a.title:
        ax.set_title(a.title)
    fig.savefig(a.png, bbox_inches="tight")
    print(f"bcm_render: {len(cell_pts)} cells of {len(gcells)} grains -> {a.png}")


if __name__ == "__main__":
    main()
