#!/usr/bin/env python3
"""The crushing force of the diametral test: python3 peak.py force.txt
Prints the peak plate force, the displacement at it, and the bonds lost up to it and in all."""
import sys

rows = [[float(x) for x in line.split()] for line in open(sys.argv[1] if len(sys.argv) > 1 else 'force.txt')
        if line.strip() and not line.startswith('#')]
peak = max(rows, key=lambda r: r[2])
print(f'peak plate force {peak[2]:.4g} N at {peak[1] * 1e6:.3f} um of plate displacement (t = {peak[0] * 1e3:.4f} ms); '
      f'bonds lost up to it: {int(peak[3])} in tension, {int(peak[4])} in shear; at the end: '
      f'{int(rows[-1][3])} in tension, {int(rows[-1][4])} in shear, plate force {rows[-1][2]:.4g} N')
