#!/usr/bin/env python3
"""Numbers and figures of docs/xiao2019.md from the two finished runs.

    flexdem run scenarios/xiao2019_flexible.ron      # runs/xiao2019_flexible/
    flexdem run scenarios/xiao2019_rigid.ron         # runs/xiao2019_rigid/
    python3 tools/xiao2019_report.py [FLEXIBLE_DIR RIGID_DIR] [--flexdem PATH]

Prints the comparison table (Markdown) and writes the figures to docs/xiao2019/ with
`flexdem plot`. Only the standard library is used.
"""
import csv, math, pathlib, subprocess, sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
args = [a for a in sys.argv[1:] if not a.startswith("--")]
flexdem = next((sys.argv[i + 1] for i, a in enumerate(sys.argv) if a == "--flexdem"), str(ROOT / "target/release/flexdem"))
flex_dir = pathlib.Path(args[0] if args else ROOT / "runs/xiao2019_flexible")
rigid_dir = pathlib.Path(args[1] if len(args) > 1 else ROOT / "runs/xiao2019_rigid")


def read(d):
    with open(d / "series.csv") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


F, R = read(flex_dir), read(rigid_dir)


def peak(s, col):
    vals = [(v, t) for v, t in zip(s[col], s["time_s"]) if math.isfinite(v)]
    return max(vals) if vals else (float("nan"), float("nan"))


def at(s, col, t):
    k = min(range(len(s["time_s"])), key=lambda i: abs(s["time_s"][i] - t))
    return s[col][k]


def impact(s):
    return s["debris_impact_time_s"][-1]


def front_speed(s):
    """Largest particle speed up to the first impact."""
    t0 = impact(s)
    return max(v for v, t in zip(s["debris_max_speed_m_per_s"], s["time_s"]) if t <= t0)


def rest_time(s, level=0.01):
    """First time after impact at which W_k falls below `level`."""
    for w, t in zip(s["debris_W_k"], s["time_s"]):
        if math.isfinite(w) and t > impact(s) and w < level:
            return t
    return float("nan")


def pressure(s):
    f, t = peak(s, "barrier_normal_force_N")
    return f / at(s, "barrier_loaded_area_m2", t)


def estimate(d):
    out = subprocess.run([flexdem, "estimate", "--from-run", str(d / "series.csv")], capture_output=True, text=True)
    total = next((l for l in out.stdout.splitlines() if l.startswith("F = ")), "F = nan kN")
    inputs = next((l for l in out.stdout.splitlines() if l.startswith("from the run")), "")
    return float(total.split("=")[-1].split()[0]), inputs


def row(name, paper, ours, unit, fmt="{:.2f}"):
    if isinstance(paper, str):
        diff = ""
        paper_s = paper
    else:
        paper_s = fmt.format(paper)
        diff = f"{100 * (ours / paper - 1):+.0f} %" if paper and math.isfinite(ours) else ""
    print(f"| {name} | {paper_s} | {fmt.format(ours)} | {unit} | {diff} |")


print("| quantity | study | flexdem | unit | difference |")
print("|---|---|---|---|---|")
row("first impact, net", 1.58, impact(F), "s")
row("first impact, wall", 1.58, impact(R), "s")
row("largest (front) speed before impact", 11.0, front_speed(R), "m/s", "{:.1f}")
row("mean debris speed at impact (rigid run)", 4.2, at(R, "debris_mean_speed_m_per_s", impact(R)), "m/s")
row("largest speed at 2.8 s, net", 8.42, at(F, "debris_max_speed_m_per_s", 2.8), "m/s")
row("largest speed at 2.8 s, wall", 6.31, at(R, "debris_max_speed_m_per_s", 2.8), "m/s")
for c, paper in [("Cab5", 152.64), ("Cab4", 58.85)]:
    row(f"peak tension {c}", paper, peak(F, f"{c}_max_tension_N")[0] / 1e3, "kN", "{:.1f}")
for c in ["Cab1", "Cab2", "Cab3", "Cab6"]:
    row(f"peak tension {c}", "—", peak(F, f"{c}_max_tension_N")[0] / 1e3, "kN", "{:.1f}")
for c, paper in [("Cab5", 0.83), ("Cab4", 1.05)]:
    row(f"peak mid-point deflection {c}", paper, peak(F, f"{c}_midpoint_deflection_m")[0], "m")
m, tm = peak(F, "mesh_max_tension_N")
row("peak mesh tension", 38.58, m / 1e3, "kN", "{:.1f}")
row("time of peak mesh tension", 2.41, tm, "s")
row("deposit depth at the net (end)", 1.02, F["debris_approach_depth_m"][-1], "m")
row("deposit depth at the wall (end)", 2.42, R["debris_approach_depth_m"][-1], "m")
fn, tfn = peak(F, "barrier_normal_force_N")
fr, tfr = peak(R, "barrier_normal_force_N")
row("peak total normal force, net", 1260.5, fn / 1e3, "kN", "{:.0f}")
row("peak total normal force, wall", 2287.9, fr / 1e3, "kN", "{:.0f}")
row("time of peak force, net", "—", tfn, "s")
row("time of peak force, wall", "—", tfr, "s")
row("loaded area at peak, wall", 27.83, at(R, "barrier_loaded_area_m2", tfr), "m²")
row("loaded area at peak, net", 27.83, at(F, "barrier_loaded_area_m2", tfn), "m²")
row("peak mean pressure, wall", 82.21, pressure(R) / 1e3, "kN/m²", "{:.1f}")
row("peak mean pressure, net", 48.87, pressure(F) / 1e3, "kN/m²", "{:.1f}")
row("debris at rest (W_k < 1 %), wall", 3.08, rest_time(R), "s")
row("debris at rest (W_k < 1 %), net", 4.0, rest_time(F), "s")
row("dead-zone fraction F_m at the end, wall", "—", R["debris_F_m"][-1], "")
row("dead-zone fraction F_m at the end, net", "—", F["debris_F_m"][-1], "")
row("broken bonds", "none reported", F["broken_bonds"][-1], "", "{:.0f}")
ef, inf = estimate(flex_dir)
er, inr = estimate(rigid_dir)
print()
print(f"Empirical formula from each run (`flexdem estimate --from-run`):\n")
print(f"- wall: {inr}; formula {er:.1f} kN vs the run's peak {fr / 1e3:.1f} kN (study: 2251.8 vs 2287.9 kN)")
print(f"- net: {inf}; formula {ef:.1f} kN vs the run's peak {fn / 1e3:.1f} kN (study: 1981.9 vs 1260.5 kN)")

out = ROOT / "docs" / "xiao2019"
out.mkdir(parents=True, exist_ok=True)
fcsv, rcsv = flex_dir / "series.csv", rigid_dir / "series.csv"


def plot(name, title, label, scale, *series):
    cmd = [flexdem, "plot", "--out", str(out / name), "--title", title, "--label", label, "--scale", str(scale), *series]
    subprocess.run(cmd, check=True, capture_output=True)


cabs = [f"{fcsv}@Cab{k}_max_tension_N=Cab{k}" for k in range(1, 7)]
plot("fig09_cable_tension.png", "Fig. 9: cable tension (flexible)", "largest bond tension (kN)", 1000, *cabs)
defl = [f"{fcsv}@Cab{k}_midpoint_deflection_m=Cab{k}" for k in range(1, 7)]
plot("fig10_cable_deflection.png", "Fig. 10: cable mid-point deflection (flexible)", "deflection along the flow (m)", 1, *defl)
plot("fig11_mesh_tension.png", "Fig. 11: largest mesh tension (flexible)", "tension (kN)", 1000, f"{fcsv}@mesh_max_tension_N=mesh")
plot("fig12_w_k.png", "Fig. 12: kinetic energy ratio W_k", "W_k", 1, f"{fcsv}@debris_W_k=flexible net", f"{rcsv}@debris_W_k=rigid wall")
plot("fig13_f_m.png", "Fig. 13: dead-zone mass fraction F_m", "F_m", 1, f"{fcsv}@debris_F_m=flexible net", f"{rcsv}@debris_F_m=rigid wall")
plot("fig16_normal_force.png", "Fig. 16: total normal impact force", "normal force (kN)", 1000,
     f"{fcsv}@barrier_normal_force_N=flexible net", f"{rcsv}@barrier_normal_force_N=rigid wall")
print(f"\nfigures written to {out.relative_to(ROOT)}/", file=sys.stderr)
