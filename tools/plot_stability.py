#!/usr/bin/python3
"""Plots vkd stability's relative errors: plot_stability.py STABILITY.csv OUT.png

Two log-log panels: relative error against |x|/h (distance of the box from the origin over its
smallest half-width) and against the smallest angle of the triangles meeting the box, one marker
per method; exact zeros are drawn at 1e-18, rows with failures circled in red, the 1e-12 target
dashed. Writes OUT.png (vkd passes a temporary name and renames it). Needs Debian's
python3-matplotlib (run with /usr/bin/python3)."""
import csv, math, os, sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt

parent = os.getppid()
rows = list(csv.DictReader(open(sys.argv[1])))
out = sys.argv[2]
FLOOR = 1e-18
methods = []
for r in rows:
    if r['method'] not in methods:
        methods.append(r['method'])
fig, axes = plt.subplots(1, 2, figsize=(13, 5))
markers = 'osD^v<>p*'
for ax, key, label in [(axes[0], 'dist_over_h', '|x|_inf / min h'), (axes[1], 'min_angle_deg', 'smallest angle in the box (degrees)')]:
    for mi, m in enumerate(methods):
        xs, ys, fx, fy = [], [], [], []
        for r in rows:
            if r['method'] != m:
                continue
            x = float(r[key])
            x = max(x, 1e-3) if key == 'dist_over_h' else max(x, 1e-15)
            e = float(r['rel_error']) if r['rel_error'] not in ('', 'nan') else float('nan')
            y = FLOOR if e == 0 else (1e3 if (math.isnan(e) or math.isinf(e)) else max(e, FLOOR))
            xs.append(x)
            ys.append(y)
            if r['failures']:
                fx.append(x)
                fy.append(y)
        ax.scatter(xs, ys, marker=markers[mi % len(markers)], label=m, alpha=0.7)
        if fx:
            ax.scatter(fx, fy, s=120, facecolors='none', edgecolors='r', label=m + ' (failure)')
    ax.axhline(1e-12, color='k', linestyle='--', linewidth=0.8, label='1e-12 target')
    ax.set_xscale('log')
    ax.set_yscale('log')
    ax.set_xlabel(label)
    ax.set_ylabel('relative error against exact (0 drawn at 1e-18)')
    ax.grid(True, which='both', alpha=0.3)
    ax.legend(fontsize=8)
fig.suptitle('vkd stability: %d rows over %d cases' % (len(rows), len({r['case'] for r in rows})))
fig.tight_layout()
fig.savefig(out, dpi=100, format='png')
if os.getppid() != parent:  # vkd was interrupted meanwhile: it can no longer rename or remove the file
    os.remove(out)
    sys.exit(1)
