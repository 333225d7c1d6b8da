#!/usr/bin/env python3
"""`vkd check --reference GOLDEN`: against a stored exact reference, the same verdicts, z-values and
JUnit report as the recomputing check, on every repository case (genuine, perturbed and biased
results); golden files that do not fit the case are refused (exit 2, one line naming the golden
file, nothing written).
Usage: golden_check_test.py PATH_TO_VKD SOURCE_DIR"""
import json, math, os, re, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_util import CliTest, has_mesh, repository_cases  # noqa: E402

vkd, src = sys.argv[1], sys.argv[2]
T = CliTest(vkd)
check, run, path = T.check, T.run, T.path


def write_json(name, obj):
    with open(path(name), 'w') as f:
        json.dump(obj, f)
    return path(name)


def factor(case, out, *args):
    r = run('factor', case, '--out', out, *args)
    assert r.returncode == 0, (case, args, r.stderr)
    with open(out) as f:
        return json.load(f)


def without_run_info(text):
    """A check's report minus what may differ between the two runs: its time and the reference's origin."""
    text = re.sub(r'vkd check: exact reference .*\n', '', text)
    text = re.sub(r' time="[0-9.]+"', '', text)
    return re.sub(r'    <properties>\n(.*\n)*?    </properties>\n', '', text)


def scaled(results, fn):
    """Results with every non-null factor v (stderr s) replaced by fn(v, s)."""
    out = json.loads(json.dumps(results))
    for q in out['queries']:
        se = q.get('stderr', {})
        for k in ('full', 'observer'):
            if k in q and q[k] is not None:
                q[k] = fn(q[k], se.get(k, 0) or 0)
        if 'ancestors' in q:
            sa = se.get('ancestors') or [0] * len(q['ancestors'])
            q['ancestors'] = [None if v is None else fn(v, s or 0) for v, s in zip(q['ancestors'], sa)]
    return out


cases = repository_cases(src)
check('repository cases found', len(cases) >= 30, str(len(cases)))
cases = [c for c in cases if has_mesh(c, src)]
for n, case in enumerate(cases):
    name = os.path.relpath(case, src)
    golden = path('golden%d.json' % n)
    g = factor(case, golden, '--method', 'exact', '--digits', '30')
    exact = factor(case, path('exact%d.json' % n), '--method', 'exact')
    mc = factor(case, path('mc%d.json' % n), '--method', 'mc', '--samples', '4096', '--seed', str(n))
    sets = {
        'genuine exact': exact,
        'genuine mc': mc,
        'perturbed 1e-6': scaled(exact, lambda v, s: v * (1 + 1e-6)),
        'biased 6 stderr': scaled(mc, lambda v, s: v + 6 * s),
    }
    for what, res in sets.items():
        rp = write_json('res%d.json' % n, res)
        a = run('check', case, rp, '--junit', path('a.xml'))
        b = run('check', case, rp, '--reference', golden, '--junit', path('b.xml'))
        ja, jb = open(path('a.xml')).read(), open(path('b.xml')).read()
        same = (a.returncode == b.returncode and a.returncode in (0, 1) and
                without_run_info(a.stdout) == without_run_info(b.stdout) and without_run_info(ja) == without_run_info(jb))
        check('%s, %s: same verdicts, z-values and JUnit report (exit %d)' % (name, what, a.returncode), same,
              '\n--- recomputed\n%s%s\n--- stored\n%s%s' % (a.stdout, a.stderr, b.stdout, b.stderr))
        if n == 0 and what == 'genuine exact':
            check('JUnit says recomputed / stored', 'name="reference" value="recomputed"' in ja and
                  'name="reference" value="stored"' in jb and ('value="%s"' % golden) in jb, jb[:600])
            check('stdout says where the reference came from', 'exact reference recomputed' in a.stdout and
                  ('exact reference stored in ' + golden) in b.stdout, b.stdout)
    check('%s: genuine exact passes, perturbed fails' % name,
          run('check', case, write_json('r.json', exact), '--reference', golden).returncode == 0 and
          (all(v == 0 for q in exact['queries'] for v in [q['full'], q.get('observer', 0)] + q.get('ancestors', [])) or
           run('check', case, write_json('r.json', sets['perturbed 1e-6']), '--reference', golden).returncode == 1))


# --- refusals: exit 2, one line naming the golden file, nothing on stdout, no JUnit written ---
def refused(name, case, results, golden, needle=''):
    junit = path('refused.xml')
    if os.path.exists(junit):
        os.remove(junit)
    r = run('check', case, results, '--reference', golden, '--junit', junit)
    lines = [l for l in r.stderr.strip().splitlines() if not l.startswith('vkd: warning')]
    check(name + ': refused (exit 2, one line naming the golden file%s, nothing written)' % (', ' + repr(needle) if needle else ''),
          r.returncode == 2 and r.stdout == '' and len(lines) == 1 and golden in lines[0] and needle in lines[0] and
          not os.path.exists(junit), 'exit %d, stderr %r, stdout %r' % (r.returncode, r.stderr[-400:], r.stdout[:200]))


base = json.load(open(os.path.join(src, 'cases', 'default', 'case.json')))
base_case = write_json('base.json', base)
golden = path('golden_base.json')
g = factor(base_case, golden, '--method', 'exact', '--digits', '30')
exact = factor(base_case, path('exact_base.json'), '--method', 'exact')
res = path('exact_base.json')
check('default case: golden passes its own exact factors',
      run('check', base_case, res, '--reference', golden).returncode == 0)

moved = json.loads(json.dumps(base))
t = moved['scene']['triangles'][0][0]
t[0] = math.nextafter(t[0], math.inf)
refused('one vertex moved by one ulp', write_json('moved.json', moved), res, golden, 'does not match the case')
other_h = json.loads(json.dumps(base))
other_h['kernel']['h'] = (other_h['kernel']['h'] * 1.5) if not isinstance(other_h['kernel']['h'], list) else [v * 1.5 for v in other_h['kernel']['h']]
refused('another h', write_json('h.json', other_h), res, golden, 'does not match the case')
fewer = json.loads(json.dumps(base))
fewer['queries'] = fewer['queries'][:-1]
refused('a query removed from the case', write_json('fewer.json', fewer),
        write_json('fewer_res.json', {'queries': exact['queries'][:-1]}), golden, 'does not match the case')
no_obs = json.loads(json.dumps(base))
no_obs['observer'] = [v + 1 for v in no_obs['observer']]
refused('another observer', write_json('obs.json', no_obs), res, golden, 'does not match the case')

lacking = json.loads(json.dumps(g))
lacking['queries'] = lacking['queries'][:-1]
refused('golden lacks a query (digest kept)', base_case, res, write_json('lacking.json', lacking), 'queries')
mc_golden = path('mc_golden.json')
factor(base_case, mc_golden, '--method', 'mc', '--samples', '64')
refused('golden made by --method mc', base_case, res, mc_golden, 'not made by vkd factor --method exact')
cf_golden = path('cf_golden.json')
factor(base_case, cf_golden, '--method', 'closed-form')
refused('golden made by --method closed-form', base_case, res, cf_golden, 'not made by vkd factor --method exact')
undigested = json.loads(json.dumps(g))
del undigested['digest']
refused('golden without digest', base_case, res, write_json('undigested.json', undigested), 'digest')
obs_golden = path('obs_golden.json')
factor(base_case, obs_golden, '--method', 'exact', '--sides', 'observer')
has_anc = any(q.get('ancestors') for q in exact['queries'])
check('default case has ancestors (for the --sides observer refusal)', has_anc)
refused('golden made with --sides observer, results with ancestor factors', base_case, res, obs_golden, 'ancestor')
obs_only = {'queries': [{'full': q['full'], 'observer': q['observer']} for q in exact['queries']]}
check('golden made with --sides observer accepts results without ancestor factors',
      run('check', base_case, write_json('obs_only.json', obs_only), '--reference', obs_golden).returncode == 0)
no_factor = json.loads(json.dumps(g))
del no_factor['queries'][0]['observer']
refused('golden lacks an observer factor', base_case, res, write_json('no_factor.json', no_factor), 'observer')
broken = path('broken_golden.json')
with open(broken, 'w') as f:
    f.write('{"method": "exact",\n "queries": [,]}')
refused('malformed golden file (line named)', base_case, res, broken, broken + ':2:')
refused('missing golden file', base_case, res, path('nope.json'), 'cannot open')

T.finish()
