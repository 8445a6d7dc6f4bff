#!/usr/bin/env python3
"""The crushing force of the diametral test: python3 peak.py force.txt
Prints the crushing force (the largest plate force the grain carries while it is in one piece:
once it has split, the plates press its fragments, which can jam against the side walls), the
displacement at it, and the bonds lost up to it and in all."""
import sys


def read(path):
    """rows of force.txt: time, plate displacement, plate force, lost in tension, lost in shear,
    fragments"""
    return [[float(x) for x in line.split()] for line in open(path) if line.strip() and not line.startswith('#')]


def crushing_peak(rows):
    """the row of the largest force while the grain is one fragment"""
    whole = [r for r in rows if r[5] <= 1] or rows[:1]
    return max(whole, key=lambda r: r[2])


if __name__ == '__main__':
    rows = read(sys.argv[1] if len(sys.argv) > 1 else 'force.txt')
    peak = crushing_peak(rows)
    print(f'peak plate force {peak[2]:.4g} N at {peak[1] * 1e6:.3f} um of plate displacement (t = {peak[0] * 1e3:.4f} ms); '
          f'bonds lost up to it: {int(peak[3])} in tension, {int(peak[4])} in shear; at the end: '
          f'{int(rows[-1][3])} in tension, {int(rows[-1][4])} in shear, plate force {rows[-1][2]:.4g} N')
