#!/usr/bin/python3
"""CLI tests of issue 6: `vkd stability` (outputs, exact column against the cases' closed forms
computed here with Fractions, bad input), bad input of every command (one line naming file and
line, exit 2, nothing written), interruption (SIGINT, SIGTERM: exit 130/143 with a message, no
truncated or temporary file) and a large streamed OBJ scene (peak memory, the refusal naming the
limit). Usage: stiff_cli_test.py PATH_TO_VKD SOURCE_DIR
Env: VKD_LARGE_TRIANGLES (default 2000000) sets the size of the streamed scene; 10000000 for
issue 6's 10-million-triangle measurement."""
import csv, glob, json, os, signal, subprocess, sys, tempfile, time
from fractions import Fraction

vkd, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
tmp = tempfile.mkdtemp()
failures = []


def check(name, cond, detail=''):
    print(('ok   ' if cond else 'FAIL ') + name + ((': ' + str(detail)) if detail and not cond else ''), flush=True)
    if not cond:
        failures.append(name)


def write(name, text):
    p = os.path.join(tmp, name)
    os.makedirs(os.path.dirname(p), exist_ok=True)
    with open(p, 'w') as f:
        f.write(text if isinstance(text, str) else json.dumps(text))
    return p


def run(*args, env=None, cwd=None):
    e = dict(os.environ)
    e.update(env or {})
    return subprocess.run([vkd] + list(args), capture_output=True, text=True, timeout=900, env=e, cwd=cwd)


def leftovers(folder):
    return [f for f in glob.glob(os.path.join(folder, '**', '*'), recursive=True) if '.tmp.' in os.path.basename(f)]


def bad(name, args, needle, out=None, env=None):
    r = run(*args, env=env)
    lines = [l for l in r.stderr.strip().splitlines() if not l.startswith('vkd: warning')]
    ok = r.returncode == 2 and r.stdout == '' and len(lines) == 1 and needle in lines[0]
    if out is not None:
        ok = ok and not os.path.exists(out)
    check(name + ': exit 2, one line naming %r, nothing written' % needle, ok,
          'exit %d, stderr %r, stdout %r' % (r.returncode, r.stderr[-400:], r.stdout[:100]))


floor = [[[-4, -4, 0], [4, -4, 0], [4, 4, 0]], [[-4, -4, 0], [4, 4, 0], [-4, 4, 0]]]


def case(**kw):
    c = {'scene': {'triangles': floor}, 'kernel': {'h': 0.5}, 'observer': [0, 0, 1], 'queries': [{'x': [0, 0, 0]}]}
    c.update(kw)
    return c


good = write('good.json', case())

# --- vkd stability ----------------------------------------------------------------------------
st = os.path.join(tmp, 'st')
r = run('stability', '--out', st, cwd=src)
check('stability on cases/stiff: exit 0', r.returncode == 0, r.stderr[-500:])
for f in ['stability.csv', 'stability.md', 'stability.png']:
    check('stability wrote ' + f, os.path.isfile(os.path.join(st, f)) and os.path.getsize(os.path.join(st, f)) > 0)
check('stability: no temporary file left', leftovers(st) == [])
rows = list(csv.DictReader(open(os.path.join(st, 'stability.csv')))) if os.path.isfile(os.path.join(st, 'stability.csv')) else []
cases = sorted(glob.glob(os.path.join(src, 'cases', 'stiff', '*.json')))
names = {os.path.splitext(os.path.basename(c))[0] for c in cases}
check('stability: a closed-form and an mc row for every stiff case',
      {r['case'] for r in rows if r['method'] == 'closed-form'} == names and {r['case'] for r in rows if r['method'] == 'mc'} == names)
# the exact column against the closed forms of the cases, computed here (correctly rounded doubles)
met = 0
for c in cases:
    j = json.load(open(c))
    n = os.path.splitext(os.path.basename(c))[0]
    for qi, q in enumerate(j['queries']):
        for factor, v in q.get('expect', {}).items():
            vals = v if factor == 'ancestors' else [v]
            for a, val in enumerate(vals):
                if not isinstance(val, str):
                    continue  # sums of square roots: checked exactly by the Catch2 stiff test
                fname = factor if factor != 'ancestors' else 'ancestors[%d]' % a
                got = [float(r['exact']) for r in rows if r['case'] == n and r['query'] == str(qi) and r['factor'] == fname and r['method'] == 'mc']
                want = float(Fraction(val))
                check('stability exact column %s q%d %s == closed form %r' % (n, qi, fname, want), got != [] and all(g == want for g in got), got)
                met += 1
check('stability: at least 25 closed forms compared', met >= 25, met)
md = open(os.path.join(st, 'stability.md')).read() if os.path.isfile(os.path.join(st, 'stability.md')) else ''
check('stability.md has the failure table', 'Failures by kind' in md and '| closed-form |' in md and '| mc |' in md)
bad('stability: unknown method', ['stability', good, '--out', os.path.join(tmp, 'st_bad'), '--methods', 'nope'], 'nope',
    out=os.path.join(tmp, 'st_bad'))
write('st_badcase/ok.json', case())
write('st_badcase/zz_bad.json', case(kernel={'h': -1}))
bad('stability: one bad case in a folder', ['stability', os.path.join(tmp, 'st_badcase'), '--out', os.path.join(tmp, 'st_bad2')],
    'zz_bad.json', out=os.path.join(tmp, 'st_bad2'))
bad('stability: missing case', ['stability', os.path.join(tmp, 'none.json'), '--out', os.path.join(tmp, 'st_bad3')], 'none.json',
    out=os.path.join(tmp, 'st_bad3'))

# --- bad input: readers -------------------------------------------------------------------------
def mesh_case(name, text, **kw):
    write(name, text)
    return write(name + '.json', case(scene={'file': name}, **kw))

bad('OBJ malformed number', ['factor', mesh_case('num.obj', 'v 0 0 0\nv 1 0 0\nv 0 1.0.0 0\nf 1 2 3\n')], 'num.obj:3:')
bad('OBJ NaN', ['factor', mesh_case('nan2.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n')], 'nan2.obj:3:')
bad('OBJ infinity', ['factor', mesh_case('inf.obj', 'v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n')], 'inf.obj:2:')
bad('OBJ overflowing number', ['factor', mesh_case('ovf.obj', 'v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n')], 'ovf.obj:2:')
bad('OBJ zero face index', ['factor', mesh_case('zero.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n')], 'zero.obj:4:')
bad('OBJ negative index out of range', ['factor', mesh_case('neg.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n')], 'neg.obj:4:')
bad('OBJ face with two vertices', ['factor', mesh_case('two.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n')], 'two.obj:4:')
bad('OBJ empty scene', ['factor', mesh_case('empty.obj', '# nothing\nv 0 0 0\n')], 'empty scene')
bad('OBJ vertex with two coordinates', ['factor', mesh_case('v2.obj', 'v 0 0\n')], 'v2.obj:1:')
bad('OFF out-of-range index', ['factor', mesh_case('r.off', 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n')], 'r.off')
bad('unknown mesh format', ['factor', mesh_case('m.xyz', 'x')], 'unknown mesh format')
bad('h not finite', ['factor', write('hinf.json', '{"scene": {"triangles": [[[0,0,0],[1,0,0],[0,1,0]]]},\n "kernel": {"h": 1e999},\n "queries": [{"x": [0,0,0]}]}')], 'hinf.json:2:')
bad('h NaN token', ['factor', write('hnan.json', '{"scene": {"triangles": [[[0,0,0],[1,0,0],[0,1,0]]]},\n "kernel": {"h": NaN},\n "queries": [{"x": [0,0,0]}]}')], 'hnan.json:2:')
bad('h a string', ['factor', write('hs.json', case(kernel={'h': '1'}))], 'kernel.h')
bad('h with two axes', ['factor', write('h2.json', case(kernel={'h': [1, 1]}))], 'kernel.h')
bad('x with two coordinates', ['factor', write('x2.json', case(queries=[{'x': [0, 0]}]))], 'queries[0].x')
bad('malformed expect', ['factor', write('ex.json', case(queries=[{'x': [0, 0, 0], 'expect': {'full': '1/0'}}]))], 'expect.full')
bad('expect observer without observer', ['factor', write('ex2.json', {'scene': {'triangles': floor}, 'kernel': {'h': 1},
                                                                     'queries': [{'x': [0, 0, 0], 'expect': {'observer': '1'}}]})], 'needs an observer')
bad('scene limit (VKD_MAX_TRIANGLES)', ['factor', good], 'VKD_MAX_TRIANGLES', env={'VKD_MAX_TRIANGLES': '1'})
bad('malformed VKD_MAX_TRIANGLES', ['factor', good], 'VKD_MAX_TRIANGLES', env={'VKD_MAX_TRIANGLES': 'lots'})
r = run('factor', write('unk2.json', case(kernel={'h': 0.5, 'shape': 'box'})))
check('unknown nested key warned, not fatal', r.returncode == 0 and "unknown key 'shape'" in r.stderr, r.stderr)

# --- bad input: estimate, domains, check, report ----------------------------------------------
phot = write('ph.csv', 'px,py,pz,ax,ay,az,power,tri\n0.1,0.1,0,0,0,2,1,0\n')
est_case = write('est.json', case(queries=[{'x': [0.1, 0.2, 0]}]))
r = run('estimate', est_case, '--photons', phot)
check('estimate on a good case: exit 0', r.returncode == 0, r.stderr)
bad('estimate: NaN photon', ['estimate', est_case, '--photons', write('phn.csv', 'px,py,pz,ax,ay,az,power,tri\n0.1,0.1,0,0,0,2,1,0\nnan,0,0,0,0,2,1,0\n')], 'phn.csv:3:')
bad('estimate: photon triangle out of range', ['estimate', est_case, '--photons', write('phr.csv', 'px,py,pz,ax,ay,az,power,tri\n0.1,0.1,0,0,0,2,1,9\n')], 'phr.csv:2:')
bad('estimate: malformed photon number', ['estimate', est_case, '--photons', write('phm.csv', 'px,py,pz,ax,ay,az,power,tri\n0.1,0.1x,0,0,0,2,1,0\n')], 'phm.csv:2:')
bad('estimate: missing photon file', ['estimate', est_case, '--photons', os.path.join(tmp, 'nope.csv')], 'nope.csv')
bad('estimate: unknown normalization', ['estimate', est_case, '--photons', phot, '--normalize', 'guess'], 'guess')
bad('estimate: unknown stage', ['estimate', est_case, '--photons', phot, '--stages', 'VO,XX'], 'XX')
bad('estimate: missing observer', ['estimate', write('eno.json', {'scene': {'triangles': floor}, 'kernel': {'h': 0.5}, 'queries': [{'x': [0.1, 0.2, 0]}]}),
                                   '--photons', phot], 'observer')
bad('estimate: empty scene', ['estimate', write('ees.json', case(scene={'triangles': []})), '--photons', phot], 'empty scene')
out = os.path.join(tmp, 'est_out.json')
bad('estimate: bad input writes no --out', ['estimate', write('eh.json', case(kernel={'h': 0})), '--photons', phot, '--out', out], 'kernel.h', out=out)
dom = os.path.join(tmp, 'dom_bad')
bad('domains: zero face index', ['domains', mesh_case('zero2.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n'), '--out', dom], 'zero2.obj:4:', out=dom)
bad('domains: h <= 0', ['domains', write('dh.json', case(kernel={'h': [1, 0, 1]})), '--out', dom], 'kernel.h', out=dom)
bad('domains: malformed JSON', ['domains', write('dm.json', '{"scene":\n\n [}'), '--out', dom], 'dm.json:3:', out=dom)
res = write('res.json', {'method': 'mine', 'queries': [{'full': 0.1}]})
bad('check: malformed results', ['check', good, write('resm.json', '{"queries": [\n{"full": 0.1,,}]}')], 'resm.json:2:')
bad('check: results not finite', ['check', good, write('resn.json', '{"queries": [{"full": 1e999}]}')], 'resn.json')
bad('check: missing results file', ['check', good, os.path.join(tmp, 'nores.json')], 'nores.json')
bad('check: --rtol negative', ['check', good, res, '--rtol', '-1'], 'rtol')
bad('check: --alpha out of range', ['check', good, res, '--alpha', '2'], 'alpha')
bad('check: bad case', ['check', write('cb.json', case(queries=[{}])), res], 'without x')
junit = os.path.join(tmp, 'j.xml')
bad('check: bad input writes no --junit', ['check', good, write('resm2.json', '{'), '--junit', junit], 'resm2.json', out=junit)
rep = os.path.join(tmp, 'rep_bad')
bad('report: --seeds 1', ['report', good, '--out', rep, '--seeds', '1'], 'seeds', out=rep)
bad('report: --samples 1', ['report', good, '--out', rep, '--samples', '1'], 'samples', out=rep)
bad('report: bad case', ['report', good, write('rb.json', case(observer=[0, 'a', 0])), '--out', rep], 'observer', out=rep)
r = run('factor', good, '--method', 'mc', '--samples', '0')
check('factor: --samples 0: exit 2, nothing on stdout', r.returncode == 2 and r.stdout == '')
r = run('nosuchcommand')
check('unknown command: exit 2', r.returncode == 2)


# --- interruption -------------------------------------------------------------------------------
def interrupt(name, args, folder, sig, delay, want):
    p = subprocess.Popen([vkd] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(delay)
    alive = p.poll() is None
    p.send_signal(sig)
    out, err = p.communicate(timeout=120)
    files = glob.glob(os.path.join(folder, '**', '*'), recursive=True) if os.path.isdir(folder) else \
        ([folder] if os.path.exists(folder) else [])
    complete = True
    for f in files:
        if f.endswith('.json') and os.path.isfile(f):
            try:
                json.load(open(f))
            except Exception:
                complete = False
        if f.endswith(('.vtp', '.vtm')):
            complete = complete and open(f).read().rstrip().endswith('</VTKFile>')
    check('%s: still running at %.1f s, exit %d, a message, no temporary or truncated file' % (name, delay, want),
          alive and p.returncode == want and ('interrupted' in err or 'terminated' in err) and leftovers(os.path.dirname(folder)) == []
          and complete and out == '', 'alive %s exit %s err %r files %s' % (alive, p.returncode, err[-200:], files[:5]))

long_case = write('long.json', {'scene': {'file': 'grid.obj'},
                                'kernel': {'h': 0.5}, 'observer': [0.1, 0.2, 3],
                                'queries': [{'x': [0.01 * i, 0.0, 0.0], 'ancestors': [[0.0, 1.0, 2.0]]} for i in range(200)]})
with open(os.path.join(tmp, 'grid.obj'), 'w') as f:   # a 40x40 floor grid and a 10x10 grid of occluders above it
    n = 40
    for i in range(n + 1):
        for j in range(n + 1):
            f.write('v %r %r 0\n' % (-2 + 4 * i / n, -2 + 4 * j / n))
    for i in range(n):
        for j in range(n):
            a = i * (n + 1) + j + 1
            f.write('f %d %d %d\nf %d %d %d\n' % (a, a + n + 1, a + n + 2, a, a + n + 2, a + 1))
    base = (n + 1) ** 2
    for i in range(10):
        for j in range(10):
            x, y = -1 + 0.2 * i, -1 + 0.2 * j
            for p in [(x, y), (x + 0.1, y), (x + 0.1, y + 0.1), (x, y + 0.1)]:
                f.write('v %r %r 0.7\n' % p)
            k = base + 4 * (10 * i + j) + 1
            f.write('f %d %d %d %d\n' % (k, k + 1, k + 2, k + 3))
for sig, want, delay in [(signal.SIGINT, 130, 1.5), (signal.SIGTERM, 143, 1.5)]:
    d = os.path.join(tmp, 'int_%d' % sig)
    os.makedirs(d)
    interrupt('factor --out, %s' % signal.Signals(sig).name, ['factor', long_case, '--out', os.path.join(d, 'res.json')],
              os.path.join(d, 'res.json'), sig, delay, want)
    interrupt('domains --out, %s' % signal.Signals(sig).name, ['domains', long_case, '--out', os.path.join(d, 'dom')],
              os.path.join(d, 'dom'), sig, delay + 1.5, want)
    interrupt('stability --out, %s' % signal.Signals(sig).name, ['stability', long_case, '--out', os.path.join(d, 'st')],
              os.path.join(d, 'st'), sig, delay, want)

# --- large scene: streamed, bounded memory, or refused naming the limit --------------------------
N = int(os.environ.get('VKD_LARGE_TRIANGLES', '2000000'))
side = int((N // 2) ** 0.5)
big = os.path.join(tmp, 'big.obj')
t0 = time.time()
with open(big, 'w') as f:  # a side x side grid of squares over [-1, 1]^2 at z = 0: 2 side^2 triangles
    step = 2.0 / side
    f.writelines('v %r %r 0\n' % (-1 + step * i, -1 + step * j) for i in range(side + 1) for j in range(side + 1))
    w = side + 1
    f.writelines('f %d %d %d\nf %d %d %d\n' % (a, a + w, a + w + 1, a, a + w + 1, a + 1)
                 for a in (i * w + j + 1 for i in range(side) for j in range(side)))
ntri = 2 * side * side
print('large scene: %d triangles, %.0f MB of OBJ written in %.1f s' % (ntri, os.path.getsize(big) / 1e6, time.time() - t0))
bigcase = write('big.json', {'scene': {'file': 'big.obj'}, 'kernel': {'h': 0.25}, 'queries': [{'x': [0.125, -0.0625, 0.0625]}]})


def peak_of(args, env=None):
    e = dict(os.environ)
    e.update(env or {})
    t = time.time()
    pid = os.fork()
    if pid == 0:
        os.environ.update(e)
        fd = os.open(os.path.join(tmp, 'peak.out'), os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        fe = os.open(os.path.join(tmp, 'peak.err'), os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        os.dup2(fd, 1)
        os.dup2(fe, 2)
        os.execv(vkd, [vkd] + args)
    _, status, ru = os.wait4(pid, 0)
    return os.waitstatus_to_exitcode(status), open(os.path.join(tmp, 'peak.out')).read(), \
        open(os.path.join(tmp, 'peak.err')).read(), ru.ru_maxrss * 1024, time.time() - t

rc, out, err, peak, secs = peak_of(['factor', bigcase, '--method', 'closed-form'])
print('large scene: loaded and integrated %d triangles (closed-form) in %.1f s, peak RSS %.0f MB (%.0f bytes per triangle)'
      % (ntri, secs, peak / 1e6, peak / ntri))
ok = rc == 0
if ok:
    got = json.loads(out)['queries'][0]['full']
    h = Fraction(1, 4)

    def e1(a, b):
        a, b = max(a, Fraction(-1)), min(b, Fraction(1))
        return Fraction(3, 4) * ((b - a) - (b ** 3 - a ** 3) / 3)
    want = float(h * e1(Fraction(-1), Fraction(1)) * h * e1(Fraction(-1), Fraction(1)) * Fraction(3, 4) * (1 - Fraction(1, 4) ** 2))
    check('large scene: closed-form equals the closed form of the floor (1e-12)', abs(got - want) <= 1e-12 * want, (got, want))
# under AddressSanitizer (tools/sanitize sets VKD_SANITIZED) shadow memory and quarantine make the
# peak meaningless: the bounds are checked in the plain build only
sanitized = os.environ.get('VKD_SANITIZED') == '1'
check('large scene: streamed load in bounded memory (<= 400 bytes per triangle + 200 MB)%s' % (' [bound not checked: sanitized]' if sanitized else ''),
      ok and (sanitized or peak <= 400 * ntri + 200e6), (rc, err[-300:], peak))
limit = ntri // 2
rc, out, err, peak2, secs = peak_of(['factor', bigcase, '--method', 'closed-form'], env={'VKD_MAX_TRIANGLES': str(limit)})
lines = err.strip().splitlines()
check('large scene over VKD_MAX_TRIANGLES=%d: refused, exit 2, one line naming the limit and the line, nothing on stdout' % limit,
      rc == 2 and out == '' and len(lines) == 1 and str(limit) in lines[0] and 'VKD_MAX_TRIANGLES' in lines[0] and 'big.obj:' in lines[0], err)
check('large scene refusal stops reading at the limit (peak %.0f MB)%s' % (peak2 / 1e6, ' [bound not checked: sanitized]' if sanitized else ''),
      sanitized or peak2 <= 400 * limit + 200e6)

print('%d failures' % len(failures))
sys.exit(1 if failures else 0)
