"""Deposit profile from a flexdem particle dump: the height of the top of a group's
particles along the flow, in bins, within a strip across the channel.

    python3 tools/deposit_profile.py runs/xiao2019_rigid/dump/particles_<step>.csv [OUT.png]

Needs only Python's standard library to print the profile; draws it with matplotlib if
that is installed and OUT.png is given.
"""
import csv, sys
from collections import defaultdict

BIN, HALF_WIDTH, GROUP = 0.25, 2.0, "debris"  # bin along x (m), strip |y| < HALF_WIDTH (m)
top = defaultdict(float)
for r in csv.DictReader(open(sys.argv[1])):
    if r["group"] == GROUP and abs(float(r["y_m"])) < HALF_WIDTH:
        k = int(float(r["x_m"]) // BIN)
        top[k] = max(top[k], float(r["z_m"]) + float(r["radius_m"]))
profile = [((k + 0.5) * BIN, top[k]) for k in sorted(top)]
for x, z in profile:
    print(f"x = {x:6.2f} m   top of the deposit z = {z:5.2f} m")
if len(sys.argv) > 2:
    import matplotlib.pyplot as plt
    plt.step(*zip(*profile), where="mid")
    plt.xlabel("x along the flow (m)"), plt.ylabel("top of the debris (m)"), plt.savefig(sys.argv[2])
