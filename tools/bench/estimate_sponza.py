#!/usr/bin/env python3
"""Benchmark (printed, not asserted): `vkd estimate` with 10^6 photons on Sponza at a handful of
floor points. Photons lie uniformly on the scene's triangles (by area); a third come straight from
one point light (shared ancestor), the rest have their own ancestors. Prints the time per point.
Usage: estimate_sponza.py [VKD] [SHARED_DIR] [N_PHOTONS]"""
import json, os, random, subprocess, sys, tempfile, time

vkd = sys.argv[1] if len(sys.argv) > 1 else 'build/vkd'
shared = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), '../../../shared')
n = int(sys.argv[3]) if len(sys.argv) > 3 else 1000000
obj = os.path.join(shared, 'scenes/sponza.obj')
verts, tris = [], []
for line in open(obj):
    if line.startswith('v '):
        verts.append(tuple(float(t) for t in line.split()[1:4]))
    elif line.startswith('f '):
        idx = [int(t.split('/')[0]) for t in line.split()[1:]]
        idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
        for k in range(1, len(idx) - 1):
            tris.append((verts[idx[0]], verts[idx[k]], verts[idx[k + 1]]))


def area(t):
    a, b, c = t
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    cx = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    return 0.5 * sum(x * x for x in cx) ** 0.5


random.seed(0)
w = [area(t) for t in tris]
light = (0.0, 120.0, 0.0)
picks = random.choices(range(len(tris)), weights=w, k=n)
tmp = tempfile.mkdtemp()
pfile = os.path.join(tmp, 'photons.csv')
with open(pfile, 'w') as f:
    f.write('px,py,pz,ax,ay,az,power,tri\n')
    for i, t in enumerate(picks):
        a, b, c = tris[t]
        r1, r2 = random.random(), random.random()
        if r1 + r2 > 1:
            r1, r2 = 1 - r1, 1 - r2
        p = [a[m] + r1 * (b[m] - a[m]) + r2 * (c[m] - a[m]) for m in range(3)]
        anc = light if i % 3 == 0 else (random.uniform(-100, 100), random.uniform(5, 100), random.uniform(-40, 40))
        f.write('%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.6g,%d\n' % (*p, *anc, 1e-3, t))
# estimation points: first vertices of floor triangles near the centre (exactly on a triangle)
floor = [t for t in range(len(tris)) if max(abs(tris[t][v][1] - tris[t][0][1]) for v in range(3)) < 1e-9
         and tris[t][0][1] < 1 and abs(tris[t][0][0]) < 100 and abs(tris[t][0][2]) < 40]
qs = [{'x': list(tris[t][0])} for t in random.sample(floor, 5)]
case = os.path.join(tmp, 'case.json')
json.dump({'scene': {'file': obj}, 'kernel': {'h': 4}, 'observer': [-80, 25, 5], 'queries': qs}, open(case, 'w'))
t0 = time.time()
r = subprocess.run([vkd, 'estimate', case, '--photons', pfile], capture_output=True, text=True)
dt = time.time() - t0
if r.returncode != 0:
    print(r.stderr)
    sys.exit(1)
j = json.loads(r.stdout)
for q in j['queries']:
    st = q['stages']
    print('point: %.3f s; photons in box %d; E none %.4g, VONOVA %.4g, VONOVANA %.4g (%d ancestors)' % (
        q['time_s'], st['none']['photons_used'], st['none']['E'], st['VONOVA']['E'], st['VONOVANA']['E'],
        st['VONOVANA']['distinct_ancestors']))
print('vkd estimate, %d photons on Sponza, %d points: %.1f s in all (load + photon map + estimates)' % (n, len(qs), dt))
