#!/usr/bin/python3
"""Writes the procedural render cases: cases/half/case.json (a room split by a wall standing on the
floor, a point light on one side: the paper's Half) and cases/shutter/case.json (a room split by a
shutter of many horizontal slats: the paper's Shutter). All geometry is axis-aligned boxes (two
triangles per face) so that every surface point found by a ray lies on its plane exactly and walls
have two faces (no photon on one face can be seen from the other).

Usage: tools/make_cases.py [REPO_ROOT]"""
import json
import os
import sys


def quad(a, b, c, d):
    return [[a, b, c], [a, c, d]]


def box(lo, hi):
    """The six faces of an axis-aligned box (12 triangles)."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    P = lambda x, y, z: [x, y, z]
    t = []
    t += quad(P(x0, y0, z0), P(x1, y0, z0), P(x1, y1, z0), P(x0, y1, z0))  # bottom
    t += quad(P(x0, y0, z1), P(x1, y0, z1), P(x1, y1, z1), P(x0, y1, z1))  # top
    t += quad(P(x0, y0, z0), P(x1, y0, z0), P(x1, y0, z1), P(x0, y0, z1))  # y0
    t += quad(P(x0, y1, z0), P(x1, y1, z0), P(x1, y1, z1), P(x0, y1, z1))  # y1
    t += quad(P(x0, y0, z0), P(x0, y1, z0), P(x0, y1, z1), P(x0, y0, z1))  # x0
    t += quad(P(x1, y0, z0), P(x1, y1, z0), P(x1, y1, z1), P(x1, y0, z1))  # x1
    return t


def room(w, d, h):
    """The inside of a closed room [0,w] x [0,d] x [0,h] (each face one quad)."""
    return box([0, 0, 0], [w, d, h])


def half():
    tris = room(4, 2, 2)
    tris += box([2.0, 0.0, 0.0], [2.1, 2.0, 1.5])  # the wall standing on the floor
    return {
        "note": "the paper's Half scene, built by tools/make_cases.py: room 4 x 2 x 2 (z up), a wall 0.1 "
                "thick and 1.5 high at x = 2 standing on the floor, a point light on the left side; the "
                "camera above the wall looks down on the floor on both sides",
        "scene": {"triangles": tris},
        "kernel": {"h": 0.15},
        "observer": [2.05, 0.15, 1.95],
        "camera": {"look_at": [2.05, 1.3, 0.0], "up": [0, 0, 1], "fov": 70, "resolution": [48, 36]},
        "lights": [{"type": "point", "position": [1.2, 1.0, 1.2], "power": 100}],
        "materials": {"default": 0.5},
        "queries": [{"x": [2.2, 1.0, 0.0]}],
    }


def shutter():
    tris = room(4, 2, 2)
    for k in range(10):  # ten slats 0.12 high with gaps of 0.08, from the floor up
        tris += box([2.0, 0.0, 0.2 * k], [2.1, 2.0, 0.2 * k + 0.12])
    return {
        "note": "the paper's Shutter scene, built by tools/make_cases.py: room 4 x 2 x 2 (z up) split at x = 2 "
                "by a shutter of ten slats (0.1 deep, 0.12 high, gaps 0.08); a point light on the left "
                "side, the camera on the right looks at the shutter and the floor in its light",
        "scene": {"triangles": tris},
        "kernel": {"h": 0.1},
        "observer": [3.6, 1.0, 1.3],
        "camera": {"look_at": [2.1, 1.0, 0.4], "up": [0, 0, 1], "fov": 60, "resolution": [48, 36]},
        "lights": [{"type": "point", "position": [0.8, 1.0, 1.8], "power": 100}],
        "materials": {"default": 0.5},
        "queries": [{"x": [2.3, 1.0, 0.0]}],
    }


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    for name, case in (("half", half()), ("shutter", shutter())):
        d = os.path.join(root, "cases", name)
        os.makedirs(d, exist_ok=True)
        path = os.path.join(d, "case.json")
        tmp = path + ".tmp"
        tris = case["scene"]["triangles"]
        case["scene"]["triangles"] = "@TRIS@"
        text = json.dumps(case, indent=1)
        text = text.replace('"@TRIS@"', "[\n  " + ",\n  ".join(json.dumps(t) for t in tris) + "\n ]")
        case["scene"]["triangles"] = tris
        with open(tmp, "w") as f:
            f.write(text + "\n")
        os.replace(tmp, path)
        print(path)


if __name__ == "__main__":
    main()
