#!/usr/bin/env python3
"""`--shard I/N` and `vkd merge`: over 1, 2, 3 and 7 shards, the merged parts equal the unsharded
output byte for byte except time_s (factor: every repository and stiff case, exact at 30 digits and
the other methods; estimate: every repository case, exact and Monte Carlo factors; domains: the
shards' folders together equal the unsharded folder). Bad merges are refused: exit 2, one line,
nothing written.
Usage: shard_merge_test.py PATH_TO_VKD SOURCE_DIR"""
import filecmp, json, os, random, re, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_util import CliTest, has_mesh, repository_cases  # noqa: E402

vkd, src = sys.argv[1], sys.argv[2]
T = CliTest(vkd)
check, run, path = T.check, T.run, T.path
SHARDS = (1, 2, 3, 7)


def no_time(text):
    return re.sub(r'"time_s": [^,\n]+', '"time_s": T', text)


def augmented(case_path, n, on_surface=None):
    """The case with its queries and shifted copies, up to n queries, as a file (absolute mesh path)."""
    c = json.load(open(case_path))
    if 'file' in c['scene']:
        c['scene']['file'] = os.path.abspath(os.path.join(os.path.dirname(case_path), c['scene']['file']))
    h = c['kernel']['h'] if not isinstance(c['kernel']['h'], list) else min(c['kernel']['h'])
    rng = random.Random(len(c['queries']) * 7919 + n)
    base = c['queries']
    qs = list(base)
    tries = 0
    while len(qs) < n and tries < 20 * n:
        tries += 1
        q = json.loads(json.dumps(base[len(qs) % len(base)]))
        q.pop('expect', None)
        d = [rng.uniform(-0.4, 0.4) * h for _ in range(3)]
        if on_surface:  # move along one axis only, kept where x stays on a triangle
            m = rng.randrange(3)
            d = [d[k] if k == m else 0 for k in range(3)]
        q['x'] = [a + b for a, b in zip(q['x'], d)]
        if on_surface and not on_surface(c, q):
            continue
        qs.append(q)
    c['queries'] = qs
    out = path('aug_%s_%d.json' % (re.sub(r'\W', '_', os.path.relpath(case_path, src)), n))
    json.dump(c, open(out, 'w'))
    return out, c


def sharded_equals(label, argv, shards=SHARDS, out_flag='--out'):
    """Runs argv unsharded and in each shard count, merges, compares."""
    whole = path('whole.json')
    r = run(*argv, out_flag, whole)
    if r.returncode != 0:
        check(label + ': unsharded run', False, r.stderr[-300:])
        return
    want = no_time(open(whole).read())
    for n in shards:
        parts = []
        for i in range(n):
            p = path('part%d.json' % i)
            r = run(*argv, '--shard', '%d/%d' % (i, n), out_flag, p)
            if r.returncode != 0:
                check('%s, %d shards: shard %d' % (label, n, i), False, r.stderr[-300:])
                return
            parts.append(p)
        random.Random(n).shuffle(parts)  # merge does not depend on the parts' order
        merged = path('merged.json')
        r = run('merge', *parts, '--out', merged)
        got = no_time(open(merged).read()) if r.returncode == 0 else r.stderr
        check('%s, %d shards: merged == unsharded (bytes, times aside)' % (label, n), got == want,
              r.stderr[-300:] if r.returncode else 'first difference at byte %d' %
              next((k for k, (a, b) in enumerate(zip(got, want)) if a != b), min(len(got), len(want))))


# --- factor: every repository and stiff case ---
cases = [c for c in repository_cases(src, stiff=False) if has_mesh(c, src)]
stiff = [c for c in repository_cases(src) if c not in cases and '/stiff/' in c]
for case in cases + stiff:
    name = os.path.relpath(case, src)
    aug, c = augmented(case, 8)
    sharded_equals('factor exact --digits 30, ' + name, ['factor', aug, '--method', 'exact', '--digits', '30'])
    if case in cases:
        sharded_equals('factor exact --sides observer, ' + name, ['factor', aug, '--sides', 'observer'], shards=(3,))
        for m in ('closed-form', 'float-split', 'mc', 'mc-stratified', 'mc-cv'):
            sharded_equals('factor %s, %s' % (m, name), ['factor', aug, '--method', m, '--samples', '64', '--seed', '5'],
                           shards=(1, 3, 7) if m == 'mc' else (3,))


# --- estimate: every repository case (queries on the scene's triangles) ---
def photons_for(c, name):
    rng = random.Random(11)
    h = c['kernel']['h'] if not isinstance(c['kernel']['h'], list) else min(c['kernel']['h'])
    y = c.get('observer', [0, 0, 1])
    p = path('photons_%s.csv' % name)
    with open(p, 'w') as f:
        f.write('px,py,pz,ax,ay,az,power,tri\n')
        for q in c['queries']:
            for _ in range(6):
                x = [a + rng.uniform(-0.5, 0.5) * h for a in q['x']]
                a = [b + rng.uniform(-0.3, 0.3) for b in y]
                f.write(','.join('%r' % v for v in x + a) + ',%r,0\n' % rng.uniform(0.5, 2))
    return p


def on_surface(c, q):
    probe = dict(c, queries=[q])
    pp = path('probe.json')
    json.dump(probe, open(pp, 'w'))
    empty = path('empty.csv')
    open(empty, 'w').write('px,py,pz,ax,ay,az,power,tri\n')
    return run('estimate', pp, '--photons', empty, '--stages', 'none').returncode == 0


for case in cases:
    name = os.path.relpath(case, src)
    aug, c = augmented(case, 6, on_surface)
    check(name + ': estimate case has several queries on triangles', len(c['queries']) >= 3, str(len(c['queries'])))
    ph = photons_for(c, re.sub(r'\W', '_', name))
    sharded_equals('estimate exact, ' + name, ['estimate', aug, '--photons', ph])
    sharded_equals('estimate mc, ' + name, ['estimate', aug, '--photons', ph, '--normalize', 'mc', '--samples', '64'],
                   shards=(2, 7))

# --- domains: the shards' folders together are the unsharded folder ---
for case in cases:
    name = os.path.relpath(case, src)
    aug, c = augmented(case, 5)
    whole = path('dom_whole_' + re.sub(r'\W', '_', name))
    r = run('domains', aug, '--out', whole)
    for n in SHARDS:
        d = path('dom_%d_%s' % (n, re.sub(r'\W', '_', name)))
        lines = []
        ok = r.returncode == 0
        for i in range(n):
            s = run('domains', aug, '--out', d, '--shard', '%d/%d' % (i, n))
            ok = ok and s.returncode == 0
            lines += s.stdout.splitlines()
        cmp = filecmp.dircmp(whole, d)

        def same_tree(dc):
            if dc.left_only or dc.right_only or dc.funny_files:
                return False
            if filecmp.cmpfiles(dc.left, dc.right, dc.common_files, shallow=False)[1:] != ([], []):
                return False
            return all(same_tree(sub) for sub in dc.subdirs.values())
        want = [l.replace(whole, d) for l in r.stdout.splitlines()]
        check('domains %s, %d shards: same files, byte for byte, and the same .vtm list' % (name, n),
              ok and same_tree(cmp) and sorted(lines) == sorted(want), r.stderr[-200:])

# --- bad merges: exit 2, one line, nothing written ---
aug, c = augmented(os.path.join(src, 'cases', 'default', 'case.json'), 6)
parts = []
for i in range(3):
    parts.append(path('bp%d.json' % i))
    assert run('factor', aug, '--shard', '%d/3' % i, '--out', parts[-1]).returncode == 0
other = path('other.json')
assert run('factor', aug, '--shard', '1/3', '--digits', '30', '--out', other).returncode == 0
whole = path('bwhole.json')
assert run('factor', aug, '--out', whole).returncode == 0
other_case = json.loads(json.dumps(c))
other_case['kernel']['h'] = other_case['kernel']['h'] * 1.25
oc = path('other_case.json')
json.dump(other_case, open(oc, 'w'))
foreign = path('foreign.json')
assert run('factor', oc, '--shard', '2/3', '--out', foreign).returncode == 0
four = path('four.json')
assert run('factor', aug, '--shard', '2/4', '--out', four).returncode == 0
edited = json.load(open(parts[1]))
edited['queries'].append(json.loads(json.dumps(edited['queries'][0])))
dup_query = path('dup_query.json')
json.dump(edited, open(dup_query, 'w'))
edited = json.load(open(parts[1]))
edited['queries'].pop()
lost_query = path('lost_query.json')
json.dump(edited, open(lost_query, 'w'))
broken = path('broken.json')
open(broken, 'w').write('{"method": "exact",\n"queries": [\n,]}')


def refused(label, args, needle):
    out = path('refused_out.json')
    if os.path.exists(out):
        os.remove(out)
    r = run('merge', *args, '--out', out)
    lines = r.stderr.strip().splitlines()
    check('merge refuses %s: exit 2, one line naming %r, nothing written' % (label, needle),
          r.returncode == 2 and len(lines) == 1 and needle in lines[0] and not os.path.exists(out) and r.stdout == '',
          'exit %d, %r' % (r.returncode, r.stderr[-300:]))


check('merge accepts the three parts', run('merge', *parts, '--out', path('ok.json')).returncode == 0)
refused('a missing part', [parts[0], parts[2]], 'shard 1/3')
refused('a duplicated part', [parts[0], parts[1], parts[1], parts[2]], 'given twice')
refused('a part of another case', [parts[0], parts[1], foreign], foreign)
refused('a part with other options (--digits)', [parts[0], other, parts[2]], other)
refused('a part of another shard count', [parts[0], parts[1], parts[2], four], four)
refused('an unsharded output', [whole], 'not a shard part')
refused('a query given twice', [parts[0], dup_query, parts[2]], 'appears twice')
refused('a query missing', [parts[0], lost_query, parts[2]], 'missing')
refused('a malformed part (line named)', [parts[0], broken, parts[2]], broken + ':3:')
refused('a missing file', [parts[0], path('nope.json'), parts[2]], 'nope.json')
r = run('factor', aug, '--shard', '3/3')
check('--shard 3/3 is bad input (exit 2)', r.returncode == 2 and 'shard' in r.stderr and r.stdout == '', r.stderr)
r = run('factor', aug, '--shard', 'x')
check('--shard x is bad input (exit 2)', r.returncode == 2 and r.stdout == '', r.stderr)
r = run('domains', aug, '--out', path('dq'), '--shard', '0/2', '--query', '1')
check('domains --shard with --query is bad input (exit 2)', r.returncode == 2, r.stderr)

T.finish()
