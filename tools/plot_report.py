#!/usr/bin/python3
"""Plots vkd report's error against run time: plot_report.py REPORT.json OUT.png

One panel per case, log-log: relative RMSE (pooled over the case's queries and non-zero factors)
against seconds per query, one line per estimator (points: sample counts), the exact method's time
per query as a vertical dashed line. The deterministic methods are one point each (rows of kind
"deterministic"): float-split as a square (relative error pooled the same way, over the queries
without failures; an open square when some queries failed, none when all did, the count in the
legend) and exact as a star at its time per query and at the floor FLOOR (its error is 0 by
definition, which a log axis cannot show); a float-split error of 0 is drawn at FLOOR too.
Writes OUT.png atomically (temporary file, then rename).
Needs Debian's python3-matplotlib (run with /usr/bin/python3)."""
import json, math, os, sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt

rep = json.load(open(sys.argv[1]))
out = sys.argv[2]
FLOOR = 1e-17  # where an error of 0 is drawn: below double rounding (1.1e-16 relative)
cases = list(rep['exact_time_per_query_s'].keys())
fig, axes = plt.subplots(1, len(cases), figsize=(6.4 * len(cases), 4.8), squeeze=False)
for ax, case in zip(axes[0], cases):
    for est in rep['estimators']:
        xs, ys, labels = [], [], []
        for n in rep['samples']:
            rows = [r for r in rep['rows'] if r['case'] == case and r['estimator'] == est and r['samples'] == n]
            rel = [r['rel_rmse'] for r in rows if r['rel_rmse'] is not None and r['rel_rmse'] > 0]
            t = [r['time_per_query_s'] for r in rows if r['factor'] == 'full']
            if not rel or not t:
                continue
            xs.append(sum(t) / len(t))
            ys.append(math.sqrt(sum(v * v for v in rel) / len(rel)))
            labels.append(n)
        if xs:
            ax.loglog(xs, ys, marker='o', label=est)
            for x, y, n in zip(xs, ys, labels):
                ax.annotate(str(n), (x, y), textcoords='offset points', xytext=(3, 3), fontsize=7)
    for m in rep.get('deterministic', []):
        rows = [r for r in rep['rows'] if r['case'] == case and r.get('kind') == 'deterministic' and r['estimator'] == m]
        t = [r['time_per_query_s'] for r in rows if r['factor'] == 'full']
        if not t:
            continue
        nq = len(t)
        failed = len({r['query'] for r in rows if r['failures']})
        rel = [r['rel_rmse'] for r in rows if not r['failures'] and r['rel_rmse'] is not None]
        x = sum(t) / len(t)
        if m == 'exact':
            ax.loglog([x], [FLOOR], linestyle='none', marker='*', markersize=13, color='k',
                      label='exact: error 0 by definition (drawn at %g), %.3g s/query' % (FLOOR, x))
            continue
        label = m + ' (deterministic)'
        if failed:
            label += ': %d of %d queries failed' % (failed, nq) + (', pooled over the others' if rel else ', no point')
        if not rel:
            ax.plot([], [], linestyle='none', marker='s', mfc='none', color='tab:red', label=label)
            continue
        y = math.sqrt(sum(v * v for v in rel) / len(rel))
        ax.loglog([x], [max(y, FLOOR)], linestyle='none', marker='s', markersize=9, color='tab:red',
                  mfc='none' if failed else 'tab:red', label=label)
        if y == 0:
            ax.annotate('0', (x, FLOOR), textcoords='offset points', xytext=(5, 3), fontsize=7)
    et = rep['exact_time_per_query_s'][case]
    if et and et > 0:
        ax.axvline(et, color='k', linestyle='--', label='exact (%.3g s/query)' % et)
    ax.set_xscale('log')
    ax.set_yscale('log')
    ax.set_xlabel('seconds per query')
    ax.set_ylabel('relative RMSE over %d seeds' % rep['seeds'])
    ax.set_title(os.path.basename(os.path.dirname(case)) + '/' + os.path.basename(case), fontsize=9)
    ax.grid(True, which='both', alpha=0.3)
    ax.legend(fontsize=8)
fig.suptitle('vkd report: error against run time (point labels: samples per query)')
fig.tight_layout()
tmp = out + '.tmp.png'
fig.savefig(tmp, dpi=110)
os.replace(tmp, out)
