#!/usr/bin/python3
"""Writes the stiff and extreme cases of issue 6 to cases/stiff/*.json (run: tools/stiff/make_cases.py).

Every case carries a one-line "note" (what it stresses). Where a factor has a closed form, the
query carries "expect": {"full" | "observer" | "ancestors": value(s)}, computed here independently
of vkd with Python's exact Fractions of the input doubles: a value is "p/q" (rational) or a list of
terms [["p/q", "r"], ...] meaning sum of (p/q) sqrt(r), r rational. Coordinates are chosen so that
every closed form's inputs are the doubles written (no decimal that rounds behind our back: each
Fraction is built from the double itself)."""
import json, os, sys
from fractions import Fraction as Fr

out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), '..', '..', 'cases', 'stiff')


def epan1(a, b):
    """int_a^b (3/4)(1-u^2) du with a, b clamped to [-1, 1]."""
    a, b = max(a, Fr(-1)), min(b, Fr(1))
    return Fr(3, 4) * ((b - a) - (b ** 3 - a ** 3) / 3) if b > a else Fr(0)


def epan0(u):
    return Fr(0) if abs(u) > 1 else Fr(3, 4) * (1 - u * u)


def rect(k, c, r0, r1):
    """Two triangles covering the axis-aligned rectangle {p_k = c, p_i in r0, p_j in r1}, i=(k+1)%3, j=(k+2)%3."""
    i, j = (k + 1) % 3, (k + 2) % 3

    def P(a, b):
        p = [0.0, 0.0, 0.0]
        p[k], p[i], p[j] = c, a, b
        return p
    return [[P(r0[0], r1[0]), P(r0[1], r1[0]), P(r0[1], r1[1])], [P(r0[0], r1[0]), P(r0[1], r1[1]), P(r0[0], r1[1])]]


def rect_F(k, c, r0, r1, x, h):
    """Exact F of that rectangle for the box at x, half-widths h: a product of 1-D integrals."""
    i, j = (k + 1) % 3, (k + 2) % 3
    X = [Fr(v) for v in x]
    H = [Fr(v) for v in h]
    fi = H[i] * epan1((Fr(r0[0]) - X[i]) / H[i], (Fr(r0[1]) - X[i]) / H[i])
    fj = H[j] * epan1((Fr(r1[0]) - X[j]) / H[j], (Fr(r1[1]) - X[j]) / H[j])
    return fi * fj * epan0((Fr(c) - X[k]) / H[k])


def q(v):
    return '%d/%d' % (v.numerator, v.denominator)


cases = {}


def add(name, note, tris, h, queries, observer=None):
    c = {'note': note, 'scene': {'triangles': tris}, 'kernel': {'h': h}}
    if observer is not None:
        c['observer'] = observer
    c['queries'] = queries
    cases[name] = c


H3 = lambda h: h if isinstance(h, list) else [h, h, h]

# --- slivers and needles ---------------------------------------------------------------------
# a rectangle 1 x 1e-12 split into two slivers (aspect ratio 1e12), inside a box of h = 1
w = 1e-12
x = [0.25, 0.0, 0.125]
add('sliver_1e12', 'a 1 x 1e-12 rectangle as two slivers of aspect ratio 1e12; F is the rectangle\'s product of 1-D integrals',
    rect(2, 0.0, (-0.5, 0.5), (0.0, w)), 1.0, [{'x': x, 'expect': {'full': q(rect_F(2, 0.0, (-0.5, 0.5), (0.0, w), x, H3(1.0)))}}])
# the unit square fanned from its centre with a point 1e-12 from a corner: two needles
e = 1e-12
c0 = [0.0, 0.0, 0.0]
ring = [[-0.5, -0.5, 0], [-0.5 + e, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0], [-0.5, -0.5 + e, 0]]
fan = [[c0, ring[t], ring[(t + 1) % len(ring)]] for t in range(len(ring))]
x = [0.1, -0.2, 0.3]
add('needles', 'the unit square fanned from its centre through points 1e-12 from a corner (needles, 1e-12 edges); F is the square\'s closed form',
    fan, 0.75, [{'x': x, 'expect': {'full': q(rect_F(2, 0.0, (-0.5, 0.5), (-0.5, 0.5), x, H3(0.75)))}}])
# a needle of length 1 and width 1e-12 through the centre of a small box (clipped at both ends)
add('needle_through_box', 'a needle triangle (length 2, base 1e-12) crossing a box of h = 0.01; clipping at both ends of a needle',
    [[[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1e-12, 0.0]]], 0.01, [{'x': [0.0, 0.0, 0.0]}])

# --- zero-area and repeated-vertex triangles ---------------------------------------------------
sq = rect(2, 0.0, (-1.0, 1.0), (-1.0, 1.0))
deg = [[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.1, 0.1, 0.0]],       # repeated vertex
       [[0.0, 0.0, 0.1], [0.1, 0.1, 0.1], [0.2, 0.2, 0.1]],       # collinear (zero area)
       [[0.05, 0.05, 0.05]] * 3]                                   # a point
x = [0.0, 0.0, 0.0]
add('degenerate_triangles', 'zero-area, collinear and repeated-vertex triangles inside the box: they add nothing and never block',
    sq + deg, 0.5, [{'x': x, 'expect': {'full': q(rect_F(2, 0.0, (-1.0, 1.0), (-1.0, 1.0), x, H3(0.5))),
                                        'observer': q(rect_F(2, 0.0, (-1.0, 1.0), (-1.0, 1.0), x, H3(0.5)))}}],
    observer=[0.0, 0.0, 0.3])

# --- triangles exactly on box faces, edges and corners ---------------------------------------
h = 0.5
x = [0.0, 0.0, 0.0]
on_face = rect(2, 0.5, (-1.0, 1.0), (-1.0, 1.0))                          # in the face z = hz: K = 0
on_edge = [[[0.5, -1.0, 0.5], [0.5, 1.0, 0.5], [1.5, 0.0, 1.5]]]          # meets the box along the edge x = z = h only
on_corner = [[[0.5, 0.5, 0.5], [1.5, 0.5, 0.6], [0.5, 1.5, 0.7]]]         # meets the box at the corner only
add('on_box_boundary', 'triangles exactly in a box face, along a box edge and through a box corner only: all give exactly 0',
    on_face + on_edge + on_corner, h, [{'x': x, 'expect': {'full': '0/1'}}])
# a floor whose edges lie exactly on the box faces x = +-h and y = +-h, at z = 0.25 (1/2 of h)
add('edges_on_box_faces', 'a rectangle whose edges lie exactly on four box faces: clipping must keep it whole, exactly',
    rect(2, 0.25, (-0.5, 0.5), (-0.5, 0.5)), h,
    [{'x': x, 'expect': {'full': q(rect_F(2, 0.25, (-0.5, 0.5), (-0.5, 0.5), x, H3(h)))}}])

# --- far boxes, tiny half-widths --------------------------------------------------------------
for dist, hw in [(1e6, 1e-3), (1e7, 1e-4), (1e8, 1e-6)]:
    X0 = dist + 0.1  # not a dyadic: the exact value of the double is the input
    x = [X0, -dist * 0.7, dist * 0.3]
    zc = x[2] + hw * 0.25
    r0 = (x[0] - 3 * hw, x[0] + 0.5 * hw)
    r1 = (x[1] - 0.3 * hw, x[1] + 7 * hw)
    add('far_%g_h%g' % (dist, hw), 'a box %g units from the origin with h = %g: coordinates keep ~%d bits below h; F is a product of 1-D integrals' % (dist, hw, 52 - int(__import__('math').log2(dist / hw))),
        rect(2, zc, r0, r1), hw, [{'x': x, 'expect': {'full': q(rect_F(2, zc, r0, r1, x, H3(hw)))}}])

# --- tiny and huge bandwidths ------------------------------------------------------------------
for hw in [1e-10, 1e10]:
    x = [0.3 * hw, -0.1 * hw, 0.2 * hw]
    r0, r1 = (-0.5 * hw, 0.75 * hw), (-2.0 * hw, 0.25 * hw)
    add('bandwidth_%g' % hw, 'h = %g: factors of order h^2 = %g, no underflow or overflow on the way' % (hw, hw * hw),
        rect(2, 0.0, r0, r1), hw, [{'x': x, 'expect': {'full': q(rect_F(2, 0.0, r0, r1, x, H3(hw)))}}])

# --- anisotropic boxes -------------------------------------------------------------------------
hA = [1e3, 1e-3, 1.0]
x = [10.0, 0.0001, 0.0]
r0, r1 = (-0.0005, 0.002), (-500.0, 700.0)   # rectangle in the plane x = 10 + 200 (axis 0): i = y, j = z
add('anisotropic_1e6', 'box half-widths (1e3, 1e-3, 1): axis ratio 1e6, a wall x = const and a tilted sliver in it',
    rect(0, 210.0, r0, r1) + [[[9.0, -1e-3, -0.5], [11.0, 1e-3, 0.5], [11.0, 1.1e-3, 0.5]]], hA,
    [{'x': x}])  # no closed form for the tilted sliver: checked by invariances
hB = [1e-3, 1.0, 1e3]
x = [0.0, 0.1, 0.0]
add('anisotropic_floor_1e6', 'box half-widths (1e-3, 1, 1e3) over a floor: axis ratio 1e6 within the floor\'s plane',
    rect(2, 100.0, (-1.0, 1.0), (-3.0, 3.0)), hB,
    [{'x': x, 'expect': {'full': q(rect_F(2, 100.0, (-1.0, 1.0), (-3.0, 3.0), x, hB))}}])

# --- grazing observer over a floor with a low wall ---------------------------------------------
eps = 2.0 ** -30          # ~9.3e-10 above the floor
floor = rect(2, 0.0, (-20.0, 20.0), (-20.0, 20.0))
wall = rect(0, -5.0, (-20.0, 20.0), (0.0, eps / 2))  # x = -5, y in [-20,20], z in [0, eps/2]
# the wall top's shadow on the floor ends where the ray (-10, eps) -> (-5, eps/2) meets z = 0: x = 0
x = [0.5, 0.0, 0.0]
hg = 1.0
full = rect_F(2, 0.0, (-20.0, 20.0), (-20.0, 20.0), x, H3(hg))
obs = rect_F(2, 0.0, (0.0, 20.0), (-20.0, 20.0), x, H3(hg))
add('grazing_low_wall', 'observer 2^-30 (~1e-9) above a floor, 10 units away, behind a wall 2^-31 high: the floor behind the wall is hidden up to x = 0 exactly',
    floor + wall, hg, [{'x': x, 'expect': {'full': q(full), 'observer': q(obs)}}], observer=[-10.0, 0.0, eps])
add('grazing_no_wall', 'observer 2^-30 above a floor 10 units away, nothing in between: observer == full',
    floor, hg, [{'x': x, 'expect': {'full': q(full), 'observer': q(full)}}], observer=[-10.0, 0.0, eps])

# --- occluders touching their receivers --------------------------------------------------------
# a wall x = 0 standing on the floor, z in [0, 1/4]; observer (-1, 0, 1): shadow on the floor x in [0, 1/3]
floor = rect(2, 0.0, (-4.0, 4.0), (-4.0, 4.0))
wall = rect(0, 0.0, (-4.0, 4.0), (0.0, 0.25))
x = [0.0, 0.0, 0.0]
hw = 0.5
fl = lambda a, b: rect_F(2, 0.0, (a, b), (-4.0, 4.0), x, H3(hw))
wallF = rect_F(0, 0.0, (-4.0, 4.0), (0.0, 0.25), x, H3(hw))
obs = fl(-4.0, 0.0) + fl(1 / 3, 4.0) + wallF
# with exact 1/3: the shadow edge is the rational 1/3, not the double
X = [Fr(0)] * 3
Hh = Fr(1, 2)
fl_ex = lambda a, b: Hh * epan1(a / Hh, b / Hh) * Hh * epan1(Fr(-4) / Hh, Fr(4) / Hh) * epan0(Fr(0))
obs = fl_ex(Fr(-4), Fr(0)) + fl_ex(Fr(1, 3), Fr(4)) + wallF
add('wall_on_floor', 'a wall standing on the floor (occluder touching its receiver): no leak along the foot, shadow edge at the rational 1/3',
    floor + wall, hw, [{'x': x, 'ancestors': [[-1.0, 0.0, 1.0]],
                        'expect': {'full': q(fl_ex(Fr(-4), Fr(4)) + wallF), 'observer': q(obs), 'ancestors': [q(obs)]}}],
    observer=[-1.0, 0.0, 1.0])
# a small square lying flat on the floor (coplanar, touching): never blocks
pad = rect(2, 0.0, (-0.1, 0.1), (-0.1, 0.1))
add('coplanar_overlap', 'coplanar overlapping triangles (a pad lying on the floor): both count in full, neither blocks the other',
    floor + pad, hw, [{'x': x, 'expect': {'full': q(fl_ex(Fr(-4), Fr(4)) + rect_F(2, 0.0, (-0.1, 0.1), (-0.1, 0.1), x, H3(hw))),
                                          'observer': q(fl_ex(Fr(-4), Fr(4)) + rect_F(2, 0.0, (-0.1, 0.1), (-0.1, 0.1), x, H3(hw)))}}],
    observer=[0.3, 0.2, 2.0])
# a cube resting on the floor, observer straight above: the cube's footprint is hidden, its top seen
cube_top = rect(2, 0.125, (-0.125, 0.125), (-0.125, 0.125))
cube_sides = rect(0, -0.125, (-0.125, 0.125), (0.0, 0.125)) + rect(0, 0.125, (-0.125, 0.125), (0.0, 0.125)) + \
    rect(1, -0.125, (0.0, 0.125), (-0.125, 0.125)) + rect(1, 0.125, (0.0, 0.125), (-0.125, 0.125))
# observer at (0, 0, 8): the shadow of the top square on z = 0 is the square of half-side 0.125 * 8 / (8 - 0.125)
s = Fr(1, 8) * 8 / (8 - Fr(1, 8))
box_sq = lambda a: Hh * epan1(-a / Hh, a / Hh) * Hh * epan1(-a / Hh, a / Hh)
floorF = fl_ex(Fr(-4), Fr(4))
topF = box_sq(Fr(1, 8)) * epan0(Fr(1, 8) / Hh)
full_c = floorF + topF
for k, cc, r0, r1 in [(0, -0.125, (-0.125, 0.125), (0.0, 0.125)), (0, 0.125, (-0.125, 0.125), (0.0, 0.125)),
                      (1, -0.125, (0.0, 0.125), (-0.125, 0.125)), (1, 0.125, (0.0, 0.125), (-0.125, 0.125))]:
    full_c += rect_F(k, cc, r0, r1, x, H3(hw))
# the observer is on the cube's axis, above the top: every side point below the top's rim is seen
# through the top's interior (hidden); the floor loses the top's shadow (half-side s), the top is seen
obs_c = floorF - box_sq(s) * epan0(Fr(0)) + topF
add('cube_on_floor', 'a cube resting on the floor (occluders touching the receiver along whole edges), observer above: floor minus the top\'s shadow, plus the top',
    floor + cube_top + cube_sides, hw, [{'x': x, 'expect': {'full': q(full_c), 'observer': q(obs_c)}}], observer=[0.0, 0.0, 8.0])

# --- nearly coplanar folds ---------------------------------------------------------------------
# floor for x < 0, and for x in [0, 1] the plane z = s x with s = 2^-33 (dihedral ~1.2e-10)
sl = 2.0 ** -33
fold = [[[0.0, -2.0, 0.0], [1.0, -2.0, sl], [1.0, 2.0, sl]], [[0.0, -2.0, 0.0], [1.0, 2.0, sl], [0.0, 2.0, 0.0]]]
flat = rect(2, 0.0, (-1.0, 0.0), (-2.0, 2.0))
x = [0.0, 0.0, 0.0]
hf = 0.5
S = Fr(sl)
# int over x in [0, 1/2] (clipped by the box) of (3/4)(1-(x/h)^2)(3/4)(1-(S x/h)^2) dx, times the y integral, times sqrt(1+S^2)
Hf = Fr(1, 2)
xi = Fr(0)
# polynomial integral: (9/16) int_0^H (1 - x^2/H^2)(1 - S^2 x^2/H^2) dx
a = Hf
poly = Fr(9, 16) * (a - a ** 3 / (3 * Hf ** 2) - S ** 2 * a ** 3 / (3 * Hf ** 2) + S ** 2 * a ** 5 / (5 * Hf ** 4))
yint = Hf * epan1(Fr(-2) / Hf, Fr(2) / Hf)
foldF = poly * yint
flatF = rect_F(2, 0.0, (-1.0, 0.0), (-2.0, 2.0), x, H3(hf))
add('fold_1e-10', 'a floor folded by a dihedral angle of 2^-33 (~1.2e-10 rad): the tilted half carries sqrt(1 + s^2), exactly',
    flat + fold, hf, [{'x': x, 'expect': {'full': [[q(flatF), '1/1'], [q(foldF), q(1 + S * S)]],
                                          'observer': [[q(flatF), '1/1'], [q(foldF), q(1 + S * S)]]}}],
    observer=[0.2, 0.1, 3.0])

# --- T-junctions -------------------------------------------------------------------------------
# the square [-1,1]^2 as: the lower half as two triangles, the upper half as three triangles with a
# vertex at (0, 0) on the lower half's edge (a T-junction)
T = [[[-1.0, -1.0, 0], [1.0, -1.0, 0], [1.0, 0.0, 0]], [[-1.0, -1.0, 0], [1.0, 0.0, 0], [-1.0, 0.0, 0]],
     [[-1.0, 0.0, 0], [0.0, 0.0, 0], [-1.0, 1.0, 0]], [[0.0, 0.0, 0], [1.0, 1.0, 0], [-1.0, 1.0, 0]],
     [[0.0, 0.0, 0], [1.0, 0.0, 0], [1.0, 1.0, 0]]]
occl = rect(2, 0.5, (-0.0625, 0.0625), (-0.0625, 0.0625))
x = [0.0, 0.0, 0.0]
ht = 0.5
fT = rect_F(2, 0.0, (-1.0, 1.0), (-1.0, 1.0), x, H3(ht))
shadow = Fr(1, 16) * 1 / (1 - Fr(1, 2))   # occluder at 1/2 under an observer at 1: shadow half-side 1/8
HT = Fr(1, 2)
sqF = lambda a: HT * epan1(-a / HT, a / HT) * HT * epan1(-a / HT, a / HT) * epan0(Fr(0))
occF = sqF(Fr(1, 16)) * epan0(Fr(1, 2) / HT) / epan0(Fr(0))
add('t_junction', 'a floor with a T-junction at the centre of the box under a square occluder whose shadow straddles the junction',
    T + occl, ht, [{'x': x, 'expect': {'full': q(fT + occF), 'observer': q(fT - sqF(shadow) + occF)}}], observer=[0.0, 0.0, 1.0])

# --- observer on a surface, at a vertex, inside the box ----------------------------------------
floor = rect(2, 0.0, (-4.0, 4.0), (-4.0, 4.0))
wall = rect(0, 0.25, (-4.0, 4.0), (0.0, 1.0))
x = [0.0, 0.0, 0.0]
hw = 0.5
floorF = rect_F(2, 0.0, (-4.0, 4.0), (-4.0, 4.0), x, H3(hw))
wallF = rect_F(0, 0.25, (-4.0, 4.0), (0.0, 1.0), x, H3(hw))
add('observer_on_floor', 'the observer lies on the floor (its plane contains the viewpoint: seen edge-on, 0) and sees the wall',
    floor + wall, hw, [{'x': x, 'expect': {'full': q(floorF + wallF), 'observer': q(wallF)}}], observer=[-0.3, 0.1, 0.0])
add('observer_at_vertex', 'the observer sits at a vertex of the wall (the wall is edge-on, 0) and sees the whole floor in the box',
    floor + wall, hw, [{'x': x, 'expect': {'full': q(floorF + wallF), 'observer': q(floorF)}}], observer=[0.25, -4.0, 1.0])
add('observer_in_box', 'the observer inside the kernel box, above the floor, nothing in between: observer == full',
    floor, hw, [{'x': x, 'expect': {'full': q(floorF), 'observer': q(floorF)}}], observer=[0.1, -0.05, 0.25])
add('observer_at_x', 'the observer at the estimation point x itself, which lies on the floor: everything edge-on, 0',
    floor, hw, [{'x': x, 'expect': {'full': q(floorF), 'observer': '0/1'}}], observer=[0.0, 0.0, 0.0])

# --- ancestors in a receiver's plane -----------------------------------------------------------
# observer (-0.2, 0, 2): the wall x = 1/4 (height 1) hides the floor for x in [1/4, 0.7] (the whole box beyond 1/4)
front = rect_F(2, 0.0, (-4.0, 0.25), (-4.0, 4.0), x, H3(hw))
add('ancestor_in_plane', 'ancestors in the floor\'s plane (floor edge-on: 0), at the observer (== observer) and on the wall\'s plane',
    floor + wall, hw, [{'x': x, 'ancestors': [[2.0, 0.5, 0.0], [-0.2, 0.0, 2.0], [0.25, 1.0, 0.5]],
                        'expect': {'full': q(floorF + wallF), 'observer': q(front + wallF),
                                   'ancestors': [q(wallF), q(front + wallF), q(front)]}}], observer=[-0.2, 0.0, 2.0])

# --- closed-form stressors: tilted planes far away and much larger than the box, kernels near 0 ---
def pmul(a, b):
    r = [Fr(0)] * (len(a) + len(b) - 1)
    for i, u in enumerate(a):
        for j, v in enumerate(b):
            r[i + j] += u * v
    return r


def pint(p, a, b):
    return sum(c * (b ** (i + 1) - a ** (i + 1)) / (i + 1) for i, c in enumerate(p))


def kern_poly(p0, p1, h):
    """(3/4)(1 - ((p0 + p1 X)/h)^2) as a polynomial in X."""
    return [Fr(3, 4) * (1 - p0 * p0 / (h * h)), Fr(3, 4) * (-2 * p0 * p1 / (h * h)), Fr(3, 4) * (-p1 * p1 / (h * h))]


def tilted_rect(x, h, zc, s, X0, X1, Y0, Y1):
    """The rectangle X in [X0, X1], Y in [Y0, Y1] of the plane z = zc + s (X - x0) (x0 = x[0]), as two
    triangles, and its exact F as a sum of terms [coef, radicand] (the area element sqrt(1 + s^2))."""
    x0 = x[0]
    P = lambda X, Y: [X, Y, zc + s * (X - x0)]
    tris = [[P(X0, Y0), P(X1, Y0), P(X1, Y1)], [P(X0, Y0), P(X1, Y1), P(X0, Y1)]]
    for t in tris:
        for v in t:
            assert Fr(v[2]) == Fr(zc) + Fr(s) * (Fr(v[0]) - Fr(x0)), 'vertex not exactly on the plane'
    X = [Fr(v) for v in x]
    H = [Fr(v) for v in h]
    S, Z = Fr(s), Fr(zc)
    # in local t = X - x0: u_x = t / hx, u_z = (Z - xz + S t) / hz
    lo, hi = max(Fr(X0) - X[0], -H[0]), min(Fr(X1) - X[0], H[0])
    a, b = sorted([(-H[2] - (Z - X[2])) / S, (H[2] - (Z - X[2])) / S])
    lo, hi = max(lo, a), min(hi, b)
    fx = pint(pmul(kern_poly(Fr(0), Fr(1), H[0]), kern_poly(Z - X[2], S, H[2])), lo, hi) if hi > lo else Fr(0)
    fy = H[1] * epan1((Fr(Y0) - X[1]) / H[1], (Fr(Y1) - X[1]) / H[1])
    return tris, [[q(fx * fy), q(1 + S * S)]]


x = [1e6 + 0.1, -7e5 + 0.3, 3e5 + 0.7]
hh = 1e-3
tris, F = tilted_rect(x, H3(hh), x[2] + 0.3 * hh, 0.5, x[0] - 1024.0, x[0] + 1024.0, x[1] - 1024.0, x[1] + 1024.0)
add('tilted_far_big', 'a plane of slope 1/2, 2048 units wide, through a box of h = 1e-3 a million units out: the plane offset at x cancels',
    tris, hh, [{'x': x, 'expect': {'full': F}}])
x = [1e7 + 0.1, 0.3, -1e7 + 0.7]
hh = 1e-4
tris, F = tilted_rect(x, H3(hh), x[2] + hh * (1 - 2.0 ** -20) - 0.5 * 3e-5, 0.5, x[0] - 3e-5, x[0] + 3e-5, x[1] - 1.0, x[1] + 1.0)
add('tilted_far_near_face', 'a tilted plane 1e7 out skimming a box face (1 - u_z^2 down to ~1e-6): cancellation in the kernel and the plane offset',
    tris, hh, [{'x': x, 'expect': {'full': F}}])
x = [0.25, 0.0, 0.125]
tris, F = tilted_rect(x, H3(1.0), 0.1875, 0.5, -0.5, 0.5, 0.0, 1e-12)
add('tilted_sliver_1e12', 'a tilted 1 x 1e-12 rectangle as two slivers of aspect ratio 1e12: the cross product of nearly parallel edges',
    tris, 1.0, [{'x': x, 'expect': {'full': F}}])
for hh in [0.3, 1e-5]:
    x = [0.1, 0.2, -0.4]
    zc = x[2] + hh * (1 - 2.0 ** -26)
    r0, r1 = (x[0] - 2 * hh, x[0] + 0.5 * hh), (x[1] - 0.25 * hh, x[1] + 3 * hh)
    add('near_face_h%g' % hh, 'a floor 2^-26 h below the box face z = x_z + h (h = %g): 1 - u^2 ~ 3e-8 cancels in double' % hh,
        rect(2, zc, r0, r1), hh, [{'x': x, 'expect': {'full': q(rect_F(2, zc, r0, r1, x, H3(hh)))}}])

os.makedirs(out_dir, exist_ok=True)
for name, c in cases.items():
    with open(os.path.join(out_dir, name + '.json'), 'w') as f:
        json.dump(c, f, indent=1)
        f.write('\n')
print('wrote %d cases to %s' % (len(cases), out_dir))
