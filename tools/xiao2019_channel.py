#!/usr/bin/env python3
"""Writes assets/meshes/xiao2019_channel.stl: the channel of scenarios/xiao2019_*.ron.

A 40° slope falling in +x to the toe at x = 0, z = 0 (it rises to z = 12 m at x = -14.30 m),
between two banks that make the cross-section the barrier's trapezoid: the floor 10 m wide,
the banks leaning out 0.5 m per metre of height (15 m apart 5 m above the floor). The banks
run on along the flat floor to x = 25 m; the flat floor itself is the scenario's plane z = 0.
Each bank is one plane on the slope and one on the flat: both contain the line through the
toe corner leaning out as the bank does, so they meet without a gap.

Every triangle is wound (right-hand rule) so that its normal points into the channel: a
mesh wall is one-sided, and flexdem takes its side from the winding.
"""
import math, pathlib

tan40 = math.tan(math.radians(40.0))
x_top, z_top = -12.0 / tan40, 12.0
x_end = 25.0
h = 5.0  # bank height above the floor, m

def quad(a, b, c, d):
    return [(a, b, c), (a, c, d)]

def reversed_quad(a, b, c, d):
    """The same two triangles, wound the other way."""
    return [(a, c, b), (a, d, c)]

tris = quad((x_top, -5, z_top), (0, -5, 0), (0, 5, 0), (x_top, 5, z_top))  # slope floor
for s in (-1, 1):
    floor_top, floor_toe, floor_end = (x_top, 5 * s, z_top), (0, 5 * s, 0), (x_end, 5 * s, 0)
    up = lambda p: (p[0], p[1] + 0.5 * h * s, p[2] + h)
    # Wound as the slope floor on the +y bank, which faces -y; the -y bank must face +y.
    wind = quad if s > 0 else reversed_quad
    tris += wind(floor_top, floor_toe, up(floor_toe), up(floor_top))  # bank on the slope
    tris += wind(floor_toe, floor_end, up(floor_end), up(floor_toe))  # bank on the flat

def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    u, v = (bx - ax, by - ay, bz - az), (cx - ax, cy - ay, cz - az)
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    l = math.sqrt(sum(c * c for c in n))
    return tuple(c / l for c in n)

out = ["solid xiao2019_channel"]
for t in tris:
    out.append("  facet normal %.6f %.6f %.6f" % normal(t))
    out.append("    outer loop")
    out += ["      vertex %.6f %.6f %.6f" % p for p in t]
    out += ["    endloop", "  endfacet"]
out.append("endsolid xiao2019_channel")
path = pathlib.Path(__file__).resolve().parent.parent / "assets" / "meshes" / "xiao2019_channel.stl"
path.write_text("\n".join(out) + "\n")
print(f"wrote {path.name}: {len(tris)} triangles")
