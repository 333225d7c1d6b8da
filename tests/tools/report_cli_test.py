#!/usr/bin/python3
"""CLI test of `vkd report`'s deterministic rows (float-split and exact, one point each on the
error-against-time plot): a small run (2 seeds, 16 samples) on cases/default and cases/occlusion
writes, after the stochastic rows (unchanged), one float-split and one exact row per case, query and
factor; exact's error is 0, float-split's is below 1e-12 on cases/occlusion (closed forms, split
exactly in double), report.md has both rows, and the plot script draws the points, also when
float-split failed on some or all queries of a case; and on the occluded cases mc-cv's error is at
least 3 times below mc's at 1024 samples. Times are written, never asserted.
Usage: report_cli_test.py PATH_TO_VKD SOURCE_DIR"""
import csv, json, os, shutil, subprocess, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_util import CliTest  # noqa: E402

vkd, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
T = CliTest(vkd)
check, tmp = T.check, T.tmp


def is_png(path):
    return os.path.isfile(path) and open(path, 'rb').read(8) == b'\x89PNG\r\n\x1a\n'


cases = [os.path.join(src, 'cases', c, 'case.json') for c in ('default', 'occlusion')]
out = os.path.join(tmp, 'rep')
r = subprocess.run([vkd, 'report'] + cases + ['--out', out, '--seeds', '2', '--samples', '16'],
                   capture_output=True, text=True, timeout=600)
check('report runs on default and occlusion', r.returncode == 0, r.stderr[-600:])
if r.returncode != 0:
    sys.exit(1)

rows = list(csv.DictReader(open(os.path.join(out, 'report.csv'))))
header = open(os.path.join(out, 'report.csv')).readline().strip().split(',')
check('report.csv keeps its columns in order, kind and failures appended',
      header == ['case', 'query', 'factor', 'estimator', 'samples', 'seeds', 'exact', 'mean', 'mean_signed_error',
                 'rmse', 'rel_rmse', 'mean_claimed_stderr', 'empirical_sd', 'time_per_query_s',
                 'exact_time_per_query_s', 'kind', 'failures'], header)
stoch = [x for x in rows if x['kind'] == 'stochastic']
det = [x for x in rows if x['kind'] == 'deterministic']
check('every row is stochastic or deterministic', len(stoch) + len(det) == len(rows))
check('the deterministic rows come after all stochastic rows', rows[:len(stoch)] == stoch)
check('stochastic rows: the three estimators at 16 samples over 2 seeds',
      {(x['estimator'], x['samples'], x['seeds']) for x in stoch} ==
      {(e, '16', '2') for e in ('mc', 'mc-stratified', 'mc-cv')})

# every (case, query, factor) of the stochastic rows has exactly one float-split and one exact row
keys = {(x['case'], x['query'], x['factor']) for x in stoch}
for m in ('float-split', 'exact'):
    mine = [(x['case'], x['query'], x['factor']) for x in det if x['estimator'] == m]
    check('%s: one row per case, query and factor (%d)' % (m, len(keys)), sorted(mine) == sorted(keys),
          '%d rows' % len(mine))
check('deterministic rows have samples 0, seeds 0 and claimed stderr 0',
      all(x['samples'] == '0' and x['seeds'] == '0' and float(x['mean_claimed_stderr']) == 0 for x in det))
check('deterministic rows have an empty empirical_sd (one run)', all(x['empirical_sd'] == '' for x in det))
check('deterministic rows carry the exact factor of the stochastic rows',
      all(any(s['exact'] == x['exact'] for s in stoch if (s['case'], s['query'], s['factor']) ==
              (x['case'], x['query'], x['factor'])) for x in det))
check('deterministic rows have a time per query', all(x['time_per_query_s'] != '' for x in det))

ex = [x for x in det if x['estimator'] == 'exact']
check('exact: error 0, mean = exact', all(float(x['rmse']) == 0 and float(x['mean_signed_error']) == 0 and
                                          x['mean'] == x['exact'] and not x['failures'] for x in ex))
check('exact: relative error 0 wherever exact is non-zero',
      all(float(x['rel_rmse']) == 0 for x in ex if float(x['exact']) != 0))
check('exact: time per query = the exact time of the query',
      all(x['time_per_query_s'] == x['exact_time_per_query_s'] for x in ex))

occ = [x for x in det if x['estimator'] == 'float-split' and x['case'].endswith('occlusion/case.json')]
check('float-split on occlusion: no failures', occ and all(x['failures'] == '' for x in occ))
worst = max(float(x['rel_rmse']) for x in occ if x['rel_rmse'] != '')
check('float-split on occlusion: relative error below 1e-12 on every factor (worst %.3g)' % worst, worst < 1e-12)
check('float-split: |mean - exact| = rmse',
      all(abs(abs(float(x['mean']) - float(x['exact'])) - float(x['rmse'])) <= 1e-300 + 1e-15 * float(x['rmse'])
          for x in det if x['estimator'] == 'float-split' and x['mean'] != ''))

j = json.load(open(os.path.join(out, 'report.json')))
check('report.json lists the deterministic methods', j.get('deterministic') == ['float-split', 'exact'])
check('report.json rows match report.csv (count, kind)',
      len(j['rows']) == len(rows) and [x['kind'] for x in j['rows']] == [x['kind'] for x in rows])
check('report.json: failures is a list on every row', all(isinstance(x['failures'], list) for x in j['rows']))

md = open(os.path.join(out, 'report.md')).read()
for c in cases:
    sec = md.split('## ' + c + '\n', 1)[-1].split('\n## ', 1)[0]
    check('report.md, %s: a float-split and an exact row' % os.path.basename(os.path.dirname(c)),
          '\n| float-split | - | ' in sec and '\n| exact | - | 0 (reference) | (deterministic) | ' in sec, sec)
check('error_vs_time.png is a PNG', is_png(os.path.join(out, 'error_vs_time.png')))

# the plot script with float-split failing: on one query of a case (open marker), on all (no point)
for what, bad_queries in (('one query', {0}), ('every query', None)):
    jj = json.loads(json.dumps(j))
    for x in jj['rows']:
        if x['kind'] == 'deterministic' and x['estimator'] == 'float-split' and \
                (bad_queries is None or x['query'] in bad_queries):
            x['failures'] = ['exception: made up by the test']
            x['mean'] = x['mean_signed_error'] = x['rmse'] = x['rel_rmse'] = None
    p = os.path.join(tmp, 'failed.json')
    json.dump(jj, open(p, 'w'))
    png = os.path.join(tmp, 'failed.png')
    if os.path.exists(png):
        os.remove(png)
    r = subprocess.run(['/usr/bin/python3', os.path.join(src, 'tools', 'plot_report.py'), p, png],
                       capture_output=True, text=True, timeout=300)
    check('plot_report.py runs with float-split failed on %s' % what, r.returncode == 0 and is_png(png),
          r.stderr[-600:])

# mc-cv against mc and mc-stratified at the same sample count (errors, not times): on the
# repository's occluded cases, 1024 samples over 8 seeds, its pooled relative RMSE is at least 3
# times below mc's and not above mc-stratified's (its shadow fragments make it exact up to rounding
# here), and report.md gives every estimator's gain over mc at equal time.
occluded = [os.path.join(src, 'cases', c, 'case.json') for c in ('default', 'half', 'occlusion', 'shutter')]
out2 = os.path.join(tmp, 'rep2')
r = subprocess.run([vkd, 'report'] + occluded + ['--out', out2, '--seeds', '8', '--samples', '1024', '--threads', '1'],
                   capture_output=True, text=True, timeout=600)
check('report runs on the occluded cases', r.returncode == 0, r.stderr[-600:])
rows2 = [x for x in csv.DictReader(open(os.path.join(out2, 'report.csv'))) if x['kind'] == 'stochastic']
for c in occluded:
    def pooled(est):
        v = [float(x['rel_rmse']) for x in rows2 if x['case'] == c and x['estimator'] == est and x['rel_rmse'] != '']
        return (sum(e * e for e in v) / len(v)) ** 0.5
    mc, st, cv = pooled('mc'), pooled('mc-stratified'), pooled('mc-cv')
    name = os.path.basename(os.path.dirname(c))
    check('%s: mc-cv rel. RMSE %.3g <= mc %.3g / 3 and <= mc-stratified %.3g' % (name, cv, mc, st),
          cv <= mc / 3 and cv <= st)
md2 = open(os.path.join(out2, 'report.md')).read()
check('report.md has the gain column', '| gain over mc at equal time |' in md2 and '| mc | 1024 |' in md2)

shutil.rmtree(tmp)
T.finish()
