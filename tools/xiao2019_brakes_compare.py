#!/usr/bin/env python3
"""The flexible study with and without brake rings, side by side, from two runs' series.

    python3 tools/xiao2019_brakes_compare.py runs/xiao2019_flexible/series.csv \\
        runs/xiao2019_flexible_brakes/series.csv

Prints a Markdown table: per cable Cab4–Cab6 the peak bond tension, the peak anchor force
(the fixed-sphere ring's bonds without brakes; the brake ring's force with them) and the
peak mid-point deflection; the net's peak normal force and the mesh's peak tension; with
brakes, each ring's peak force, final slip and dissipated energy. A series still being
written is read as far as it goes (the last time is printed).
"""
import csv
import sys


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], [[float(x) for x in r] for r in rows[1:] if len(r) == len(rows[0])]
    return {h: [r[k] for r in body] for k, h in enumerate(head)}


def peak(series, name, absolute=True):
    """(value, time) of the largest (absolute) value of a column, NaN-safe."""
    best = (float("nan"), float("nan"))
    for t, v in zip(series["time_s"], series[name]):
        v = abs(v) if absolute else v
        if v == v and not (v <= best[0]):
            best = (v, t)
    return best


def fmt(p, scale=1e-3, unit="kN"):
    return f"{p[0] * scale:.1f} {unit} at {p[1]:.2f} s" if p[0] == p[0] else "—"


base, brakes = read(sys.argv[1]), read(sys.argv[2])
print(f"series to t = {base['time_s'][-1]:.3f} s (without rings) and {brakes['time_s'][-1]:.3f} s (with rings)\n")
print("| quantity | without rings | with rings |")
print("|---|---|---|")
for cab, tag in [("Cab4", "4"), ("Cab5", "5"), ("Cab6", "6")]:
    print(f"| peak tension {cab} | {fmt(peak(base, f'{cab}_max_tension_N'))} | {fmt(peak(brakes, f'{cab}_max_tension_N'))} |")
    anchors = max(peak(base, f"{cab}_anchor_start_force_N"), peak(base, f"{cab}_anchor_end_force_N"))
    rings = max(peak(brakes, f"brake{tag}a_force_N"), peak(brakes, f"brake{tag}b_force_N"))
    print(f"| peak anchor force {cab} | {fmt(anchors)} | {fmt(rings)} (ring) |")
    d0, d1 = peak(base, f"{cab}_midpoint_deflection_m"), peak(brakes, f"{cab}_midpoint_deflection_m")
    print(f"| peak mid-point deflection {cab} | {fmt(d0, 1, 'm')} | {fmt(d1, 1, 'm')} |")
print(f"| peak net normal force | {fmt(peak(base, 'barrier_normal_force_N'))} | {fmt(peak(brakes, 'barrier_normal_force_N'))} |")
print(f"| peak mesh tension | {fmt(peak(base, 'mesh_max_tension_N'))} | {fmt(peak(brakes, 'mesh_max_tension_N'))} |")
print("\n| ring | peak force | slip at the end | dissipated |")
print("|---|---|---|---|")
total = 0.0
for tag in ["4a", "4b", "5a", "5b", "6a", "6b"]:
    name = f"brake{tag}"
    slip, energy = brakes[f"{name}_slip_m"][-1], brakes[f"{name}_dissipated_J"][-1]
    total += energy
    print(f"| {name} | {fmt(peak(brakes, f'{name}_force_N'))} | {slip:.3f} m | {energy / 1e3:.2f} kJ |")
print(f"\nenergy dissipated by the six rings: {total / 1e3:.2f} kJ")
