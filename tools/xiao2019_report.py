#!/usr/bin/env python3
"""Numbers and figures of docs/xiao2019.md from finished runs of the two study scenes.

    flexdem run scenarios/xiao2019_flexible.ron      # runs/xiao2019_flexible/
    flexdem run scenarios/xiao2019_rigid.ron         # runs/xiao2019_rigid/
    flexdem sweep sweeps/xiao2019_rigid_ensemble.ron # runs/xiao2019_rigid_ensemble/s0_m*/
    python3 tools/xiao2019_report.py [--flexible DIR ...] [--rigid DIR ...] [--flexdem PATH]

Each scene may be given several runs (an ensemble: realisations of one chaotic impact);
every number is then the mean ± the half-range of the runs, with the runs' count. Prints
the comparison table (Markdown) and writes the figures to docs/xiao2019/ with
`flexdem plot` (the first run of each scene, the study's values as markers). Only the
standard library is used.
"""
import csv, math, pathlib, subprocess, sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def option(name, default):
    """The values after `--name` up to the next option."""
    if f"--{name}" not in sys.argv:
        return default
    k = sys.argv.index(f"--{name}") + 1
    values = []
    while k < len(sys.argv) and not sys.argv[k].startswith("--"):
        values.append(sys.argv[k])
        k += 1
    return values


flexdem = option("flexdem", [str(ROOT / "target/release/flexdem")])[0]
flex_dirs = [pathlib.Path(d) for d in option("flexible", [ROOT / "runs/xiao2019_flexible"])]
rigid_dirs = [pathlib.Path(d) for d in option("rigid", [ROOT / "runs/xiao2019_rigid"])]


def read(d):
    with open(d / "series.csv") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


FS = [read(d) for d in flex_dirs if (d / "series.csv").exists()]
RS = [read(d) for d in rigid_dirs if (d / "series.csv").exists()]
if not FS and not RS:
    missing = ", ".join(str(d / "series.csv") for d in flex_dirs + rigid_dirs)
    sys.exit(f"error: no finished study run ({missing} not found): run the two scenes first "
             "(flexdem run scenarios/xiao2019_rigid.ron, ~6 min; scenarios/xiao2019_flexible.ron, ~1 h) "
             "or give their folders with --rigid DIR... --flexible DIR...")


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


def area_below(h):
    """The barrier's area below a deposit line h above the floor, m²: the trapezoid 10 m wide
    at the floor, widening by 1 m per metre of height (15 m at 5 m), as the paper's 27.83 m²
    is for its 2.42–2.48 m deposit."""
    h = min(max(h, 0.0), 5.0)
    return 10.0 * h + 0.5 * h * h


def estimate(d):
    out = subprocess.run([flexdem, "estimate", "--from-run", str(d / "series.csv")], capture_output=True, text=True)
    total = next((l for l in out.stdout.splitlines() if l.startswith("F = ")), "F = nan kN")
    return float(total.split("=")[-1].split()[0])


def stats(values):
    v = [x for x in values if math.isfinite(x)]
    if not v:
        return float("nan"), float("nan")
    return sum(v) / len(v), 0.5 * (max(v) - min(v))


def row(name, paper, runs, quantity, unit, fmt="{:.2f}"):
    if not runs:
        return
    mean, half = stats([quantity(s) for s in runs])
    ours = fmt.format(mean) + (f" ± {fmt.format(half)}" if len(runs) > 1 else "")
    if isinstance(paper, str):
        paper_s, diff = paper, ""
    else:
        paper_s = fmt.format(paper)
        diff = f"{100 * (mean / paper - 1):+.0f} %" if paper and math.isfinite(mean) else ""
    print(f"| {name} | {paper_s} | {ours} | {unit} | {diff} |")


kn = lambda col: (lambda s: peak(s, col)[0] / 1e3)
print(f"flexible runs: {len(FS)}, rigid runs: {len(RS)} (mean ± half the range)\n")
print("| quantity | study | flexdem | unit | difference |")
print("|---|---|---|---|---|")
row("first impact, net", 1.58, FS, impact, "s")
row("first impact, wall", 1.58, RS, impact, "s")
row("largest (front) speed before impact, wall", 11.0, RS, front_speed, "m/s", "{:.1f}")
row("mean debris speed at impact, wall", 4.2, RS, lambda s: at(s, "debris_mean_speed_m_per_s", impact(s)), "m/s")
row("mean speed in the face strip at the wall's 50 ms peak", 4.2, RS, lambda s: at(s, "debris_approach_speed_m_per_s", peak(s, "barrier_normal_force_mean_50ms_N")[1]), "m/s")
row("largest speed at 2.8 s, net", 8.42, FS, lambda s: at(s, "debris_max_speed_m_per_s", 2.8), "m/s")
row("largest speed at 2.8 s, wall", 6.31, RS, lambda s: at(s, "debris_max_speed_m_per_s", 2.8), "m/s")
for c, paper in [("Cab5", 152.64), ("Cab4", 58.85)]:
    row(f"peak tension {c}", paper, FS, kn(f"{c}_max_tension_N"), "kN", "{:.1f}")
for c in ["Cab1", "Cab2", "Cab3", "Cab6"]:
    row(f"peak tension {c}", "—", FS, kn(f"{c}_max_tension_N"), "kN", "{:.1f}")
for c, paper in [("Cab5", 0.83), ("Cab4", 1.05)]:
    row(f"peak mid-point deflection {c}", paper, FS, lambda s, c=c: peak(s, f"{c}_midpoint_deflection_m")[0], "m")
row("peak mesh tension", 38.58, FS, kn("mesh_max_tension_N"), "kN", "{:.1f}")
row("time of peak mesh tension", 2.41, FS, lambda s: peak(s, "mesh_max_tension_N")[1], "s")
row("deposit depth at the net (end)", 1.02, FS, lambda s: s["debris_approach_depth_m"][-1], "m")
row("deposit depth at the wall (end)", 2.42, RS, lambda s: s["debris_approach_depth_m"][-1], "m")
for runs, what, paper in [(FS, "net", 1260.5), (RS, "wall", 2287.9)]:
    row(f"peak total normal force, {what} (samples)", paper, runs, kn("barrier_normal_force_N"), "kN", "{:.0f}")
    row(f"peak total normal force, {what} (10 ms mean)", paper, runs, kn("barrier_normal_force_mean_10ms_N"), "kN", "{:.0f}")
    row(f"peak total normal force, {what} (50 ms mean)", paper, runs, kn("barrier_normal_force_mean_50ms_N"), "kN", "{:.0f}")
    row(f"time of the 50 ms peak, {what}", "—", runs, lambda s: peak(s, "barrier_normal_force_mean_50ms_N")[1], "s")
for runs, what in [(RS, "wall"), (FS, "net")]:
    row(f"area below the deposit line (end), {what}", 27.83, runs, lambda s: area_below(s["debris_approach_depth_m"][-1]), "m²")
    row(f"contact cells at the 50 ms peak, {what}", "—", runs, lambda s: at(s, "barrier_loaded_area_m2", peak(s, "barrier_normal_force_mean_50ms_N")[1]), "m²")
for runs, what, paper in [(RS, "wall", 82.21), (FS, "net", 48.87)]:
    row(f"peak mean pressure (50 ms peak / area below the deposit), {what}", paper, runs,
        lambda s: peak(s, "barrier_normal_force_mean_50ms_N")[0] / area_below(s["debris_approach_depth_m"][-1]) / 1e3, "kN/m²", "{:.1f}")
row("debris at rest (W_k < 1 %), wall", 3.08, RS, rest_time, "s")
row("debris at rest (W_k < 1 %), net", 4.0, FS, rest_time, "s")
row("dead-zone fraction F_m at the end, wall", "—", RS, lambda s: s["debris_F_m"][-1], "")
row("dead-zone fraction F_m at the end, net", "—", FS, lambda s: s["debris_F_m"][-1], "")
row("broken bonds", "none reported", FS, lambda s: s["broken_bonds"][-1], "", "{:.0f}")
print()
print("Empirical formula from each run (`flexdem estimate --from-run`, the paper's W = 13.5 m):\n")
for dirs, runs, what, paper in [(rigid_dirs, RS, "wall", "2251.8 vs 2287.9 kN"), (flex_dirs, FS, "net", "1981.9 vs 1260.5 kN")]:
    if runs:
        mean, half = stats([estimate(d) for d in dirs if (d / "series.csv").exists()])
        print(f"- {what}: formula {mean:.1f} ± {half:.1f} kN (study: {paper})")

out = ROOT / "docs" / "xiao2019"
out.mkdir(parents=True, exist_ok=True)
fcsv = flex_dirs[0] / "series.csv" if FS else None
rcsv = rigid_dirs[0] / "series.csv" if RS else None


def plot(name, title, label, scale, series, markers=()):
    cmd = [flexdem, "plot", "--out", str(out / name), "--title", title, "--label", label, "--scale", str(scale), *series]
    for t, v, text in markers:
        cmd += ["--marker", f"{t},{v},{text}"]
    subprocess.run(cmd, check=True, capture_output=True)


if fcsv:
    plot("fig09_cable_tension.png", "Fig. 9: cable tension (flexible)", "largest bond tension (kN)", 1000,
         [f"{fcsv}@Cab{k}_max_tension_N=Cab{k}" for k in range(1, 7)])
    plot("fig10_cable_deflection.png", "Fig. 10: cable mid-point deflection (flexible)", "deflection along the flow (m)", 1,
         [f"{fcsv}@Cab{k}_midpoint_deflection_m=Cab{k}" for k in range(1, 7)])
    plot("fig11_mesh_tension.png", "Fig. 11: largest mesh tension (flexible)", "tension (kN)", 1000,
         [f"{fcsv}@mesh_max_tension_N=mesh"], [(2.41, 38.58e3, "study")])
if fcsv and rcsv:
    plot("fig12_w_k.png", "Fig. 12: kinetic energy ratio W_k", "W_k", 1, [f"{fcsv}@debris_W_k=flexible net", f"{rcsv}@debris_W_k=rigid wall"])
    plot("fig13_f_m.png", "Fig. 13: dead-zone mass fraction F_m", "F_m", 1, [f"{fcsv}@debris_F_m=flexible net", f"{rcsv}@debris_F_m=rigid wall"])
series16 = ([f"{rcsv}@barrier_normal_force_N=rigid wall (samples)", f"{rcsv}@barrier_normal_force_mean_50ms_N=rigid wall (50 ms mean)"] if rcsv else []) + \
           ([f"{fcsv}@barrier_normal_force_N=flexible net (samples)", f"{fcsv}@barrier_normal_force_mean_50ms_N=flexible net (50 ms mean)"] if fcsv else [])
if series16:
    plot("fig16_normal_force.png", "Fig. 16: total normal impact force", "normal force (kN)", 1000, series16)
print(f"\nfigures written to {out.relative_to(ROOT)}/", file=sys.stderr)
