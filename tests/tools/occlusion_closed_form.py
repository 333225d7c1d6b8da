#!/usr/bin/env python3
"""Closed-form factors and areas of query 0 of cases/occlusion/case.json, in exact rationals,
derived by hand from the geometry (independent of vkd's code):

Box B(x): x = 0, h = 1/2, so [-1/2, 1/2]^3. Observer y = (0, 0, 3).
* Floor z = 0 covers the box: the square [-1/2, 1/2]^2 (u3 = 0).
* Wall x = 3/8, height 1: its part in the box is y in [-1/2, 1/2], z in [0, 1/2] (u1 = 3/4).
* Square occluder |x|, |y| <= 1/8 at z = 3/2. From y, its shadow on the floor is the square
  |x|, |y| <= 1/4 (scale 3 / (3 - 3/2) = 2); from ancestor a0 = (1/4, 0, 3) it is
  x in [-1/2, 0], |y| <= 1/4 (x -> 1/4 + 2 (x - 1/4)); their union is [-1/2, 1/4] x [-1/4, 1/4].
* The wall hides the floor behind it, x in [3/8, 1/2], from y: a ray from y to (p, ., 0) with
  p <= 1/2 crosses x = 3/8 at height 3 (1 - 3/(8p)) <= 3/4 < 1. (From a0 it hides only part of
  that strip, which D(y, x) excludes anyway.) Neither occluder hides any of the wall from y or a0:
  their rays to the wall pass z = 3/2 at |x| >= 3/16 > 1/8.
* Ancestor a1 = y gives V = D. Ancestor a2 = (0, 0, -1), below the floor, sees the floor from
  behind, unoccluded, but not the wall (the floor blocks every ray to a wall point with z > 0).
The kernel K = (27/64) prod (1 - u_m^2), u = (p - x) / h, integrates over an axis-aligned
rectangle in closed form: int_s^t (1 - u^2) du = G(t) - G(s), G(u) = u - u^3 / 3.

Prints JSON: {"full", "observer", "hidden", "ancestors": [..]} as factors and "area": {...},
each an exact fraction "p/q"."""
import json
from fractions import Fraction as Fr

h = Fr(1, 2)
K0 = Fr(27, 64)


def G(s, t):
    g = lambda u: u - u ** 3 / 3
    return g(t) - g(s)


def floor_rect(x0, x1, y0, y1):
    """F and area of the floor rectangle [x0, x1] x [y0, y1] (z = 0, u3 = 0)."""
    return K0 * h * h * G(x0 / h, x1 / h) * G(y0 / h, y1 / h), (x1 - x0) * (y1 - y0)


def wall():
    """F and area of the wall x = 3/8 inside the box: y in [-1/2, 1/2], z in [0, 1/2]."""
    u1 = Fr(3, 8) / h
    return K0 * (1 - u1 * u1) * h * h * G(Fr(-1), Fr(1)) * G(Fr(0), Fr(1)), Fr(1, 2)


def minus(a, *bs):
    f, ar = a
    for bf, ba in bs:
        f, ar = f - bf, ar - ba
    return f, ar


def plus(a, b):
    return a[0] + b[0], a[1] + b[1]


half = Fr(1, 2)
floor = floor_rect(-half, half, -half, half)
full = plus(floor, wall())
shadow_y = floor_rect(Fr(-1, 4), Fr(1, 4), Fr(-1, 4), Fr(1, 4))
shadow_y_a0 = floor_rect(-half, Fr(1, 4), Fr(-1, 4), Fr(1, 4))
strip = floor_rect(Fr(3, 8), half, -half, half)
observer = minus(full, shadow_y, strip)
hidden = minus(full, observer)
anc = [minus(full, shadow_y_a0, strip), observer, minus(observer, wall())]

s = lambda v: '%d/%d' % (v.numerator, v.denominator)
print(json.dumps({'full': s(full[0]), 'observer': s(observer[0]), 'hidden': s(hidden[0]),
                  'ancestors': [s(a[0]) for a in anc],
                  'area': {'full': s(full[1]), 'observer': s(observer[1]), 'hidden': s(hidden[1]),
                           'ancestors': [s(a[1]) for a in anc]}}))
