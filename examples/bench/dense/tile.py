#!/usr/bin/env python3
"""Tile a data file of bonded cells (atom_style hybrid body bcm/cell bond, as write_data writes
it) nx x ny times side by side in x and y: a settled sample becomes a wider one of nx ny times
the grains, each copy with its own atom, grain (molecule), bond and face-neighbour IDs. The
bond coefficients are left to the input script (read_data needs a bond_style before them).

  tile.py in.data out.data nx ny

A copy lies against its neighbour where the original lay against a lateral wall, so the copies
touch without overlapping; the box grows to nx and ny times its width."""
import sys


def sections(lines):
    """header lines, then {name: body lines} in file order"""
    names = {"Masses", "Bond Coeffs", "Atoms", "Velocities", "Bonds", "Bodies"}
    head, out, cur = [], {}, None
    for line in lines:
        word = line.split("#")[0].strip()
        if word in names:
            cur = word
            out[cur] = [line]
        elif cur is None:
            head.append(line)
        else:
            out[cur].append(line)
    return head, out


def main():
    src, dst, nx, ny = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    head, sec = sections(open(src).read().split("\n"))
    counts, box = {}, {}
    for line in head:
        w = line.split()
        if len(w) == 2 and w[1] in ("atoms", "bonds", "bodies"):
            counts[w[1]] = int(w[0])
        if len(w) == 4 and w[2] in ("xlo", "ylo", "zlo"):
            box[w[2][0]] = (float(w[0]), float(w[1]))
    natoms, nbonds = counts["atoms"], counts["bonds"]
    lx, ly = box["x"][1] - box["x"][0], box["y"][1] - box["y"][0]
    atoms = [l.split() for l in sec["Atoms"][1:] if l.strip()]
    nmol = max(int(a[7]) for a in atoms)
    copies = [(i, j) for j in range(ny) for i in range(nx)]

    out = []
    for line in head:
        w = line.split()
        if len(w) == 2 and w[1] in ("atoms", "bonds", "bodies"):
            line = f"{int(w[0]) * nx * ny} {w[1]}"
        elif len(w) == 4 and w[2] == "xlo":
            line = f"{box['x'][0]} {box['x'][0] + nx * lx} xlo xhi"
        elif len(w) == 4 and w[2] == "ylo":
            line = f"{box['y'][0]} {box['y'][0] + ny * ly} ylo yhi"
        out.append(line)
    out += sec["Masses"]    # not the bond coefficients: the input script sets them

    # id type x y z bodyflag mass molecule ix iy iz
    out += [sec["Atoms"][0], ""]
    for k, (i, j) in enumerate(copies):
        for a in atoms:
            b = list(a)
            b[0] = str(int(a[0]) + k * natoms)
            b[2] = repr(float(a[2]) + i * lx)
            b[3] = repr(float(a[3]) + j * ly)
            b[7] = str(int(a[7]) + k * nmol)
            out.append(" ".join(b))
    out.append("")

    vel = [l.split() for l in sec["Velocities"][1:] if l.strip()]
    out += [sec["Velocities"][0], ""]
    for k in range(len(copies)):
        out += [" ".join([str(int(v[0]) + k * natoms)] + v[1:]) for v in vel]
    out.append("")

    bonds = [l.split() for l in sec["Bonds"][1:] if l.strip()]
    out += [sec["Bonds"][0], ""]
    for k in range(len(copies)):
        out += [f"{int(b[0]) + k * nbonds} {b[1]} {int(b[2]) + k * natoms} {int(b[3]) + k * natoms}" for b in bonds]
    out.append("")

    # per body: "id nint ndouble", the integers (ending with one neighbour ID per face, 0 on the
    # grain's surface), the doubles
    body = [l for l in sec["Bodies"][1:] if l.strip()]
    parsed, p = [], 0
    while p < len(body):
        tag, nint, ndouble = (int(x) for x in body[p].split())
        p += 1
        ints = []
        while len(ints) < nint:
            ints += body[p].split()
            p += 1
        dbl = []
        while len(dbl) < ndouble:
            dbl += body[p].split()
            p += 1
        nf = int(ints[1])
        if nint != 2 + 2 * nf + sum(int(x) for x in ints[2:2 + nf]):
            sys.exit(f"body {tag}: no face neighbour IDs (written by this package's write_data?)")
        parsed.append((tag, ints, dbl))
    out += [sec["Bodies"][0], ""]
    for k in range(len(copies)):
        for tag, ints, dbl in parsed:
            nf = int(ints[1])
            nbr = [str(int(t) + k * natoms) if int(t) > 0 else "0" for t in ints[len(ints) - nf:]]
            copy = ints[:len(ints) - nf] + nbr
            out.append(f"{tag + k * natoms} {len(copy)} {len(dbl)}")
            # short lines: read_data truncates a line at 256 characters
            out += [" ".join(copy[q:q + 20]) for q in range(0, len(copy), 20)]
            out += [" ".join(dbl[q:q + 6]) for q in range(0, len(dbl), 6)]
    out.append("")
    open(dst, "w").write("\n".join(out))


if __name__ == "__main__":
    main()
