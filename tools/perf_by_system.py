#!/usr/bin/env python3
"""Where a run's time goes, per flexdem function (system or kernel), from `perf record`.

The hot loops are closures inlined into rayon and bevy_ecs generics, so perf's own symbol
names say little ("call_mut", "fold_with"). This attributes each sample to the outermost
flexdem function of its inline chain (addr2line -i on the binary's line tables), e.g.
`flexdem::bond::update_bonds`, and optionally lists the source lines inside one of them.

    perf record -F 999 -o perf.data target/release/deps/barrier_impact-<hash>
    python3 tools/perf_by_system.py perf.data target/release/deps/barrier_impact-<hash> \\
        [--tid TID] [--lines update_bonds]

Benches run 1 and then 2 threads: `perf script -F tid -i perf.data | sort | uniq -c`
shows the worker threads; pass the 1-thread worker's TID to see a single-thread profile.
Needs perf (linux-perf) and addr2line (binutils); the release profile keeps line tables.
"""
import argparse, collections, re, subprocess

ap = argparse.ArgumentParser()
ap.add_argument("data")
ap.add_argument("binary")
ap.add_argument("--tid", help="only samples of these thread ids (comma-separated)")
ap.add_argument("--lines", help="also list source lines inside functions whose name contains this")
ap.add_argument("--top", type=int, default=20)
a = ap.parse_args()

cmd = ["perf", "script", "-i", a.data, "--show-mmap-events", "-F", "ip"] + (["--tid", a.tid] if a.tid else [])
out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
binary_name = a.binary.rsplit("/", 1)[-1]
text_map, ips = None, []
for line in out.splitlines():
    s = line.strip()
    if s.startswith("PERF_RECORD_MMAP"):
        m = re.search(r"\[0x([0-9a-f]+)\(0x([0-9a-f]+)\) @ 0x([0-9a-f]+) .*r-xp (\S+)", s)
        if m and m.group(4).endswith(binary_name):
            text_map = tuple(int(m.group(k), 16) for k in (1, 2, 3))
    elif s:
        ips.append(int(s, 16))
if text_map is None:
    raise SystemExit(f"no executable mapping of {binary_name} in {a.data}")

# Process address → file virtual address: mapping start and file offset, then the text
# segment's vaddr − offset from the program headers.
segment = next(l.split() for l in subprocess.run(["readelf", "-lW", a.binary], capture_output=True, text=True).stdout.splitlines() if "LOAD" in l and "R E" in l)
delta = int(segment[2], 16) - int(segment[1], 16)
start, size, offset = text_map
counts = collections.Counter(ip - start + offset + delta for ip in ips if start <= ip < start + size)

resolved = subprocess.run(["addr2line", "-i", "-f", "-C", "-a", "-e", a.binary], input="\n".join(hex(x) for x in counts), capture_output=True, text=True).stdout.splitlines()
by_function, by_line = collections.Counter(), collections.Counter()
k = 0
while k < len(resolved):
    address = int(resolved[k], 16)
    k += 1
    frames = []  # (function, file:line), innermost first
    while k < len(resolved) and not resolved[k].startswith("0x"):
        frames.append((resolved[k], resolved[k + 1]))
        k += 2
    ours = [f for f in frames if f[0].startswith(("flexdem::", "<flexdem"))]
    name = re.sub(r"::\{\{closure\}\}", "", ours[-1][0] if ours else frames[-1][0] if frames else "?")
    by_function[name] += counts[address]
    if a.lines and a.lines in name:
        src = [loc for _, loc in frames if "/src/" in loc and "registry" not in loc and "rustc" not in loc]
        by_line[re.sub(r".*?/src/", "src/", src[0]) if src else frames[0][1]] += counts[address]

total = len(ips)
print(f"{total} samples, {sum(counts.values())} in {binary_name}")
for name, n in by_function.most_common(a.top):
    print(f"{100 * n / total:6.2f} %  {name[:140]}")
if a.lines:
    print(f"\nsource lines inside *{a.lines}*:")
    for loc, n in by_line.most_common(a.top):
        print(f"{100 * n / total:6.2f} %  {loc}")
