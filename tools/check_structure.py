#!/usr/bin/env python3
"""Cheap structure check: the dependency rules of flexdem's architecture, read from src/.

Standard library only, no cargo: it reads every `.rs` file under src/, strips comments
(`//`, `//!`, `///`, trailing `//`, nested `/* */`) and string/char literals, and takes as
an import every `crate::<module>` (and `crate::<module>::<sub>`, `crate::{a, b::c}`; a name
re-exported by `pub use` in src/lib.rs counts as its module, e.g. `crate::Scene` is
`scenario`). In src/main.rs and src/cli/** `flexdem::` counts as `crate::`. `super::` that
stays inside a folder is ignored; one that climbs to the crate root counts as `crate::`.
A file src/a.rs, src/a/mod.rs or src/a/b.rs belongs to the top-level module `a`;
src/lib.rs and src/main.rs are the roots (kept out of the module graph).

The rules (table RULES below):

 1. The floor folder src/world/ imports nothing else of the crate (only crate::world).
    Holds vacuously while src/world/ does not exist.
 2. Kernels — files whose first line starts with `//! Kernel:` — use no `bevy_ecs`, no
    `crate::scenario` and no `Plugin` (identifiers in code, not in comments).
 3. No plugin imports the scenario root: `crate::scenario` appears only in the files of
    the rule's `allowed` list (src/scenario/, src/sim.rs, src/cli/, src/study/, src/sweep/, src/lib.rs,
    src/main.rs).
 4. Plugins order against each other only through the sub-sets of src/schedule.rs: no
    `.after(crate::…)` / `.before(crate::…)` anywhere in src/.
 5. Physics never imports outputs: the modules of the rule's `physics` list do not import
    crate::diagnostics, crate::record or crate::dump.
 6. The ledger (src/diagnostics/ledger.rs) imports only crate::world (its own folder via
    `super::` is fine).
 7. No import cycle between top-level modules: in each strongly connected group of the
    module graph (Tarjan), every mutual import a → b → a and the shortest cycle through each
    other module is reported, with one concrete import (file:line) per edge to cut.

Only rules with `enforced: True` fail the run (exit 1, one message per violation: file,
line, import, rule, hint). The others are listed as "not yet enforced: rule N — K
violations". To turn a rule on once the refactor has cleared it: run
`python3 tools/check_structure.py --show N` until it lists nothing, then set
`"enforced": True` in its RULES entry.

    python3 tools/check_structure.py              # the check (CI: .ci/run)
    python3 tools/check_structure.py --show 3,7   # also list the violations of rules 3 and 7
    python3 tools/check_structure.py --show all   # ... of every rule
    python3 tools/check_structure.py --graph      # module -> modules it imports
    python3 tools/check_structure.py --self-test  # the checker on a small fake tree
"""
from __future__ import annotations

import argparse
import bisect
import re
import sys
import tempfile
from collections import defaultdict, deque
from dataclasses import dataclass, field
from pathlib import Path

# --- configuration -------------------------------------------------------------------

RULES = [
    {
        "id": 1, "enforced": True, "kind": "floor", "floor": "world",
        "statement": "the floor folder src/world/ imports nothing else of the crate (only crate::world)",
        "hint": "move what world needs into src/world/, or have the caller pass it in; world is the bottom layer",
    },
    {
        "id": 2, "enforced": True, "kind": "kernel", "marker": "//! Kernel:",
        "idents": ["bevy_ecs", "Plugin"], "modules": ["scenario"],
        "statement": "kernels (first line `//! Kernel:`) use no bevy_ecs, no crate::scenario and no Plugin",
        "hint": "a kernel takes plain data (slices, structs of crate::world) as arguments; queries, scenario types and plugins stay in the plugin that calls it",
    },
    {
        "id": 3, "enforced": True, "kind": "scenario_root", "module": "scenario",
        "allowed": ["src/scenario/", "src/sim.rs", "src/cli/", "src/study/", "src/sweep/", "src/lib.rs", "src/main.rs"],
        "statement": "no plugin imports the scenario root: crate::scenario only in src/scenario/, src/sim.rs, src/cli/, src/study/, src/sweep/, src/lib.rs, src/main.rs",
        "hint": "read the resolved values from a resource or parameter struct that the scenario/sim side builds and inserts, not the scenario types",
    },
    {
        "id": 4, "enforced": True, "kind": "ordering", "methods": ["after", "before"],
        "statement": "plugins order against each other only through sub-sets in src/schedule.rs: no .after(crate::…) / .before(crate::…)",
        "hint": "declare (or reuse) a sub-set in src/schedule.rs and use .in_set(...) on both sides instead of naming another module's system",
    },
    {
        "id": 5, "enforced": True, "kind": "layer",
        "physics": ["spawn", "broad_phase", "contact", "wall", "bond", "integrate", "external", "dissipator"],
        "outputs": ["diagnostics", "record", "dump"],
        "statement": "physics never imports outputs: spawn, broad_phase, contact, wall, bond, integrate, external, dissipator do not import crate::diagnostics, crate::record or crate::dump",
        "hint": "move the shared function or resource down to the physics side (or src/world/) and let the output import it",
    },
    {
        "id": 6, "enforced": True, "kind": "only", "file": "src/diagnostics/ledger.rs", "allowed": ["world"],
        "statement": "the ledger (src/diagnostics/ledger.rs) imports only crate::world (and its own folder via super::)",
        "hint": "move the types and energy functions the ledger reads into src/world/ (or pass them in), so it sits on the floor only",
    },
    {
        "id": 7, "enforced": True, "kind": "acyclic",
        "statement": "no import cycle between top-level modules/folders",
        "hint": "cut one edge of the cycle: move the shared item down to a lower module (e.g. src/world/) or invert the dependency through a resource",
    },
]

ROOT_FILES = ("src/lib.rs", "src/main.rs")   # crate roots, kept out of the module graph
FLEXDEM_IN = ("src/main.rs", "src/cli/")      # where `flexdem::` counts as `crate::`
CRATE_NAME = "flexdem"

# --- reading Rust ---------------------------------------------------------------------

_START = re.compile(r'//|/\*|(?<![A-Za-z0-9_])b?r#*"|"|\'')
_STRING = re.compile(r'"(?:\\.|[^"\\])*"', re.S)
_CHAR = re.compile(r"'(?:\\(?:x[0-9a-fA-F]{2}|u\{[0-9a-fA-F]{1,6}\}|.)|[^\\'\n])'")
_BLOCK = re.compile(r"/\*|\*/")
_NOT_NL = re.compile(r"[^\n]")
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_SEP = re.compile(r"\s*::\s*")
_SUPER = re.compile(r"super\s*::\s*")
_MOD_BRACES = re.compile(r"(?<![A-Za-z0-9_])mod\s+([A-Za-z_][A-Za-z0-9_]*)\s*\{|[{}]")


def _blank(s: str) -> str:
    return _NOT_NL.sub(" ", s)


def clean(text: str) -> str:
    """The text with comments and string/char literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while True:
        m = _START.search(text, i)
        if not m:
            out.append(text[i:])
            return "".join(out)
        s, tok = m.start(), m.group()
        out.append(text[i:s])
        if tok == "//":
            e = text.find("\n", s)
            e = n if e < 0 else e
        elif tok == "/*":
            depth, j = 0, s
            while True:
                b = _BLOCK.search(text, j)
                if not b:
                    e = n
                    break
                depth += 1 if b.group() == "/*" else -1
                j = b.end()
                if depth == 0:
                    e = j
                    break
        elif tok == "'":
            c = _CHAR.match(text, s)
            if not c:                      # a lifetime or a label
                out.append("'")
                i = s + 1
                continue
            e = c.end()
        elif tok == '"':
            sm = _STRING.match(text, s)
            e = sm.end() if sm else n
        else:                              # raw string r#"…"#
            close = '"' + "#" * tok.count("#")
            e = text.find(close, m.end())
            e = n if e < 0 else e + len(close)
        out.append(_blank(text[s:e]))
        i = e


def _compact(s: str) -> str:
    s = _SEP.sub("::", s.strip())
    return re.sub(r"\s+", " ", s)


def _matching(text: str, i: int, open_: str, close: str) -> int:
    """Index just past the bracket closing the one at text[i]."""
    depth = 0
    for j in range(i, len(text)):
        c = text[j]
        if c == open_:
            depth += 1
        elif c == close:
            depth -= 1
            if depth == 0:
                return j + 1
    return len(text)


def _split_top(s: str) -> list[tuple[int, str]]:
    """Split s at commas outside braces: (offset, item) pairs."""
    items, depth, start = [], 0, 0
    for j, c in enumerate(s + ","):
        if c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
        elif c == "," and depth == 0:
            item = s[start:j]
            if item.strip():
                items.append((start + len(item) - len(item.lstrip()), item.strip()))
            start = j + 1
    return items


def path_heads(text: str, p: int) -> list[tuple[str, str, int]]:
    """After `crate::` at p: (first segment, path text after `crate::`, offset) per imported path."""
    if p < len(text) and text[p] == "{":
        e = _matching(text, p, "{", "}")
        return [(_IDENT.match(item).group() if _IDENT.match(item) else item[:1], _compact(item), p + 1 + off)
                for off, item in _split_top(text[p + 1:e - 1])]
    m = _IDENT.match(text, p)
    if not m:
        return []
    j = m.end()
    while True:                            # the rest of the chain, for the message
        sep = _SEP.match(text, j)
        if not sep:
            break
        k = sep.end()
        nxt = _IDENT.match(text, k)
        if nxt:
            j = nxt.end()
        elif k < len(text) and text[k] == "{":
            j = _matching(text, k, "{", "}")
            break
        elif k < len(text) and text[k] == "*":
            j = k + 1
            break
        else:
            break
    return [(m.group(), _compact(text[p:j]), p)]


# --- the model of src/ ----------------------------------------------------------------


@dataclass
class Import:
    file: str
    line: int
    owner: str
    target: str
    text: str               # as written, e.g. crate::scenario::Scene
    via: str = ""           # how a root name was resolved, e.g. "pub use scenario::Scene"


@dataclass
class Source:
    rel: str                # src/a/b.rs
    owner: str              # a (or "" for a root)
    modpath: list[str]
    first_line: str
    text: str               # cleaned
    nl: list[int] = field(default_factory=list)
    imports: list[Import] = field(default_factory=list)

    def line(self, off: int) -> int:
        return bisect.bisect_right(self.nl, off - 1) + 1 if self.nl else 1

    @property
    def is_root(self) -> bool:
        return self.owner == ""


@dataclass
class Tree:
    root: Path
    sources: list[Source]
    modules: set[str]
    reexports: dict[str, tuple[str, str]]

    def graph(self) -> dict[str, dict[str, list[Import]]]:
        g: dict[str, dict[str, list[Import]]] = {m: {} for m in self.modules}
        for s in self.sources:
            if s.is_root:
                continue
            for imp in s.imports:
                if imp.target != imp.owner:
                    g[imp.owner].setdefault(imp.target, []).append(imp)
        return g


def _owner_and_path(rel: str) -> tuple[str, list[str]]:
    parts = rel.split("/")[1:]             # drop "src"
    if rel in ROOT_FILES or parts[0] == "bin":
        return "", []
    if parts[-1] == "mod.rs":
        parts = parts[:-1]
    else:
        parts[-1] = parts[-1][:-3]
    return parts[0], parts


def _reexports(lib_clean: str, modules: set[str]) -> dict[str, tuple[str, str]]:
    """Names that src/lib.rs re-exports with `pub use <module>::…`: name -> (module, statement)."""
    out: dict[str, tuple[str, str]] = {}
    for m in re.finditer(r"\bpub(?:\([^)]*\))?\s+use\s+([^;]+);", lib_clean):
        body = re.sub(r"^(?:crate|self)?\s*::\s*", "", m.group(1).strip())
        head = _IDENT.match(body)
        if not head or head.group() not in modules:
            continue
        toks = re.findall(r"[A-Za-z_][A-Za-z0-9_]*|::|[{},*]", body)
        for k, t in enumerate(toks):
            if not _IDENT.fullmatch(t) or t in ("as", "self"):
                continue
            nxt = toks[k + 1] if k + 1 < len(toks) else ""
            if nxt == "::":
                continue
            if nxt == "as" and k + 2 < len(toks):
                continue                   # the name after `as` is the exported one
            name = t
            out[name] = (head.group(), "pub use " + _compact(m.group(1)))
    return out


def load(root: Path) -> Tree:
    src = root / "src"
    files = sorted(p for p in src.rglob("*.rs") if p.is_file())
    raw = {p.relative_to(root).as_posix(): p.read_text(encoding="utf-8", errors="replace") for p in files}
    modules = set()
    for rel in raw:
        owner, _ = _owner_and_path(rel)
        if owner:
            modules.add(owner)
    lib = raw.get("src/lib.rs", "")
    lib_clean = clean(lib)
    reexports = _reexports(lib_clean, modules)
    sources = []
    for rel, text in raw.items():
        owner, modpath = _owner_and_path(rel)
        ct = lib_clean if rel == "src/lib.rs" else clean(text)
        s = Source(rel, owner, modpath, text.split("\n", 1)[0], ct, [m.start() for m in re.finditer("\n", ct)])
        _read_imports(s, modules, reexports)
        sources.append(s)
    return Tree(root, sources, modules, reexports)


def _read_imports(s: Source, modules: set[str], reexports: dict[str, tuple[str, str]]) -> None:
    prefixes = "crate|super"
    if any(s.rel == f or (f.endswith("/") and s.rel.startswith(f)) for f in FLEXDEM_IN):
        prefixes += "|" + CRATE_NAME
    start = re.compile(r"(?<![A-Za-z0-9_:])\$?(" + prefixes + r")\s*::\s*")
    mod_events: list[tuple[int, tuple[str, ...]]] | None = None
    mod_offsets: list[int] = []
    seen = set()
    for m in start.finditer(s.text):
        word, p = m.group(1), m.end()
        prefix = word + "::"
        if word == "super":
            ups = 1
            while (more := _SUPER.match(s.text, p)):
                ups, p = ups + 1, more.end()
            if mod_events is None:
                mod_events = _inline_mods(s.text)
                mod_offsets = [e[0] for e in mod_events]
            k = bisect.bisect_right(mod_offsets, m.start()) - 1
            full = s.modpath + list(mod_events[k][1] if k >= 0 else ())
            if ups != len(full):           # stays inside the module (or is invalid)
                continue
            prefix = "super::" * ups
        for head, text, off in path_heads(s.text, p):
            if head in modules:
                target, via = head, ""
            elif head in reexports:
                target, via = reexports[head]
            else:
                continue                   # self, *, or a root item that is no module
            line = s.line(off)
            key = (line, prefix + text)
            if key in seen:
                continue
            seen.add(key)
            s.imports.append(Import(s.rel, line, s.owner, target, prefix + text, via))


def _inline_mods(text: str) -> list[tuple[int, tuple[str, ...]]]:
    """(offset, stack of inline `mod x { … }` names open from there on), in order."""
    events, stack = [], []
    for m in _MOD_BRACES.finditer(text):
        if m.group(1):
            stack.append(m.group(1))
        elif m.group() == "{":
            stack.append(None)
        elif stack:
            stack.pop()
        events.append((m.end(), tuple(x for x in stack if x)))
    return events


# --- the rules ------------------------------------------------------------------------


@dataclass
class Violation:
    rule: int
    file: str
    line: int
    text: str
    detail: list[str] = field(default_factory=list)

    def key(self):
        return (self.rule, self.file, self.line, self.text)


def _in(rel: str, paths: list[str]) -> bool:
    return any(rel == p or (p.endswith("/") and rel.startswith(p)) for p in paths)


def _imp(imp: Import) -> str:
    return f"`{imp.text}`" + (f" ({imp.via})" if imp.via else "")


def check_floor(t: Tree, r: dict):
    srcs = [s for s in t.sources if s.owner == r["floor"]]
    if not srcs:
        return [], f"src/{r['floor']}/ does not exist yet"
    return [Violation(r["id"], i.file, i.line, _imp(i)) for s in srcs for i in s.imports if i.target != r["floor"]], None


def check_kernel(t: Tree, r: dict):
    kernels = [s for s in t.sources if s.first_line.startswith(r["marker"])]
    if not kernels:
        return [], f"no file starts with `{r['marker']}` yet"
    out = []
    ident = re.compile(r"(?<![A-Za-z0-9_])(" + "|".join(map(re.escape, r["idents"])) + r")(?![A-Za-z0-9_])")
    for s in kernels:
        seen = set()
        for m in ident.finditer(s.text):
            key = (s.line(m.start()), m.group())
            if key not in seen:
                seen.add(key)
                out.append(Violation(r["id"], s.rel, key[0], f"`{m.group()}`"))
        out += [Violation(r["id"], i.file, i.line, _imp(i)) for i in s.imports if i.target in r["modules"]]
    return sorted(out, key=lambda v: (v.file, v.line)), None


def check_scenario_root(t: Tree, r: dict):
    return [Violation(r["id"], i.file, i.line, _imp(i)) for s in t.sources if not _in(s.rel, r["allowed"])
            for i in s.imports if i.target == r["module"]], None


def check_ordering(t: Tree, r: dict):
    call = re.compile(r"\.\s*(" + "|".join(r["methods"]) + r")\s*\(")
    out = []
    for s in t.sources:
        names = "crate" + ("|" + CRATE_NAME if _in(s.rel, list(FLEXDEM_IN)) else "")
        path = re.compile(r"(?<![A-Za-z0-9_:])\$?(?:" + names + r")\s*::\s*[A-Za-z_][A-Za-z0-9_]*(?:\s*::\s*[A-Za-z_][A-Za-z0-9_]*)*")
        for m in call.finditer(s.text):
            open_ = m.end() - 1
            arg = s.text[open_:_matching(s.text, open_, "(", ")")]
            for pm in path.finditer(arg):
                out.append(Violation(r["id"], s.rel, s.line(open_ + pm.start()), f"`.{m.group(1)}({_compact(pm.group())})`"))
    return out, None


def check_layer(t: Tree, r: dict):
    srcs = [s for s in t.sources if s.owner in r["physics"]]
    if not srcs:
        return [], "none of its modules exists"
    return [Violation(r["id"], i.file, i.line, _imp(i)) for s in srcs for i in s.imports if i.target in r["outputs"]], None


def check_only(t: Tree, r: dict):
    srcs = [s for s in t.sources if s.rel == r["file"]]
    if not srcs:
        return [], f"{r['file']} does not exist"
    return [Violation(r["id"], i.file, i.line, _imp(i)) for i in srcs[0].imports if i.target not in r["allowed"]], None


def sccs(graph: dict[str, dict]) -> list[list[str]]:
    """Strongly connected components (iterative Tarjan), each sorted."""
    index, low, on, stack, out, n = {}, {}, set(), [], [], 0
    for v0 in sorted(graph):
        if v0 in index:
            continue
        index[v0] = low[v0] = n
        n += 1
        stack.append(v0)
        on.add(v0)
        work = [(v0, iter(sorted(graph[v0])))]
        while work:
            v, it = work[-1]
            for w in it:
                if w not in index:
                    index[w] = low[w] = n
                    n += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(graph[w]))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    u = work[-1][0]
                    low[u] = min(low[u], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    out.append(sorted(comp))
    return out


def shortest_cycle(graph: dict[str, dict], comp: set[str], v: str) -> list[str] | None:
    """Shortest cycle through v inside comp: [v, …, v]."""
    parent, queue = {v: None}, deque([v])
    while queue:
        u = queue.popleft()
        for w in sorted(graph[u]):
            if w not in comp:
                continue
            if w == v:
                path = [u]
                while parent[path[-1]] is not None:
                    path.append(parent[path[-1]])
                return path[::-1] + [v]
            if w not in parent:
                parent[w] = u
                queue.append(w)
    return None


def cycles(graph: dict[str, dict]) -> list[tuple[list[str], list[str]]]:
    """Per strongly connected group: every mutual import (a → b → a), then the shortest cycle
    through each module not yet on one. (cycle [a, …, a], its group) pairs."""
    out = []
    for comp in sccs(graph):
        if len(comp) < 2:
            continue
        cs, found, covered = set(comp), {}, set()
        for a in comp:
            for b in sorted(graph[a]):
                if a < b and b in cs and a in graph[b]:
                    found[(a, b)] = [a, b, a]
                    covered |= {a, b}
        for v in comp:
            if v in covered:
                continue
            c = shortest_cycle(graph, cs, v)
            if c:
                ring = c[:-1]
                k = ring.index(min(ring))
                ring = ring[k:] + ring[:k]
                found[tuple(ring)] = ring + [ring[0]]
        out += [(c, comp) for c in sorted(found.values(), key=lambda c: (len(c), c))]
    return out


def check_acyclic(t: Tree, r: dict):
    g = t.graph()
    out = []
    for c, comp in cycles(g):
        detail = [f"    (one of the cycles among {', '.join(comp)})"]
        for a, b in zip(c, c[1:]):
            imps = sorted(g[a][b], key=lambda i: (i.file, i.line))
            more = f" (+{len(imps) - 1} more import{'s' * (len(imps) > 2)} on this edge)" if len(imps) > 1 else ""
            detail.append(f"    {a} → {b}: {imps[0].file}:{imps[0].line} {_imp(imps[0])}{more}")
        first = sorted(g[c[0]][c[1]], key=lambda i: (i.file, i.line))[0]
        out.append(Violation(r["id"], first.file, first.line, "cycle " + " → ".join(c), detail))
    return out, None


CHECKS = {"floor": check_floor, "kernel": check_kernel, "scenario_root": check_scenario_root,
          "ordering": check_ordering, "layer": check_layer, "only": check_only, "acyclic": check_acyclic}


def evaluate(t: Tree) -> dict[int, tuple[list[Violation], str | None]]:
    res = {}
    for r in RULES:
        vs, vacuous = CHECKS[r["kind"]](t, r)
        seen, uniq = set(), []
        for v in vs:
            if v.key() not in seen:
                seen.add(v.key())
                uniq.append(v)
        res[r["id"]] = (uniq, vacuous)
    return res


def message(v: Violation) -> str:
    r = next(r for r in RULES if r["id"] == v.rule)
    head = f"{v.file}:{v.line}: {v.text} breaks rule {v.rule}: {r['statement']} — hint: {r['hint']}"
    return "\n".join([head] + v.detail)


# --- command line ---------------------------------------------------------------------


def run(root: Path, enforced: set[int], show: set[int], out=None) -> int:
    out = out or sys.stdout        # one stream, so a CI log keeps the order
    t = load(root)
    res = evaluate(t)
    failing = [v for rid in sorted(enforced) for v in res[rid][0]]
    for v in failing:
        print(message(v), file=out)
    for rid in sorted(show - enforced):
        for v in res[rid][0]:
            print(message(v), file=out)
    for r in RULES:
        if r["id"] not in enforced:
            n = len(res[r["id"]][0])
            print(f"not yet enforced: rule {r['id']} — {n} violation{'s' * (n != 1)}", file=out)
    vac = [f"rule {rid} vacuous: {why}" for rid, (_, why) in sorted(res.items()) if why and rid in enforced]
    extra = f" ({'; '.join(vac)})" if vac else ""
    if failing:
        print(f"structure: {len(failing)} violation{'s' * (len(failing) != 1)} of enforced rules "
              f"({len(enforced)} rules checked, {len(t.modules)} modules){extra}", file=out)
        return 1
    print(f"structure: {len(enforced)} rules checked, {len(t.modules)} modules, no violations{extra}", file=out)
    return 0


def print_graph(root: Path, out=sys.stdout) -> None:
    g = load(root).graph()
    for m in sorted(g):
        print(f"{m} -> {', '.join(sorted(g[m])) or '-'}", file=out)


def self_test() -> int:
    import io
    files = {
        "src/lib.rs": "pub mod a;\npub mod b;\npub mod c;\npub mod k;\npub mod x;\npub use x::{Thing as Thing2, f};\n",
        "src/a.rs": (
            "//! a imports b: one half of the cycle; crate::c in this doc comment is no import.\n"
            "use crate::b::B;\n"                                         # 2: a → b
            "// use crate::c::C;\n"
            "/* crate::c /* nested */ still crate::c */\n"
            "pub struct A; // trailing: crate::c::C\n"
            "pub const S: &str = \"crate::c::C and .after(crate::x::f)\";\n"
            "pub const R: &str = r#\"crate::c \"q\" .before(crate::x::f)\"#;\n"
            "pub const Q: char = '\"'; pub const E: char = '\\'';\n"
            "pub fn id<'a>(s: &'a str) -> &'a str { s }\n"
            "#[cfg(test)]\nmod tests {\n    use super::*;\n    use super::super::c;\n}\n"  # super::* stays in a; super::super:: climbs to the root: a → c
        ),
        "src/b.rs": "use crate::{a::A, Thing2};\npub struct B;\n",            # 1: b → a, b → x (re-export)
        "src/k.rs": "//! Kernel: a pure function that breaks its rule.\nuse bevy_ecs::prelude::*;\npub fn k() {}\n",
        "src/c.rs": (
            "use bevy_ecs::prelude::*; // c is no kernel: fine\n"
            "pub fn add(s: &mut Schedule) {\n"
            "    s.add_systems(g.after(crate::x::f));\n"                    # 3: rule 4
            "    s.add_systems(h.after(g).before(SomeSet::A)); // .after(crate::x::f)\n"
            "}\n"
        ),
        "src/x.rs": "pub fn f() {}\npub struct Thing;\n",
    }
    with tempfile.TemporaryDirectory() as d:
        root = Path(d)
        for rel, text in files.items():
            (root / rel).parent.mkdir(parents=True, exist_ok=True)
            (root / rel).write_text(text, encoding="utf-8")
        res = evaluate(load(root))
        got = {(v.rule, v.file, v.line) for vs, _ in res.values() for v in vs}
        want = {(2, "src/k.rs", 2), (4, "src/c.rs", 3), (7, "src/a.rs", 2)}
        assert got == want, f"violations: got {sorted(got)}, want {sorted(want)}"
        (cyc,) = res[7][0]
        assert cyc.text == "cycle a → b → a", cyc.text
        assert "src/b.rs:1" in cyc.detail[2] and len(cyc.detail) == 3, cyc.detail
        assert res[1][1] and res[2][1] is None and res[6][1], "vacuous notes"
        g = io.StringIO()
        print_graph(root, g)
        assert g.getvalue() == "a -> b, c\nb -> a, x\nc -> x\nk -> -\nx -> -\n", g.getvalue()
        o = io.StringIO()
        assert run(root, {r["id"] for r in RULES}, set(), o) == 1
        assert o.getvalue().count("breaks rule") == 3, o.getvalue()
        o = io.StringIO()
        assert run(root, {1, 3}, set(), o) == 0
        assert "not yet enforced: rule 7 — 1 violation\n" in o.getvalue(), o.getvalue()
    print("structure self-test: ok (a cycle a → b → a, a kernel importing bevy_ecs, an .after(crate::x::f); comments and strings ignored)")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--root", type=Path, default=Path(__file__).resolve().parent.parent, help="the project (holds src/)")
    ap.add_argument("--graph", action="store_true", help="print module -> modules it imports, one line per module")
    ap.add_argument("--show", default="", help="also list the violations of these rules: ids, comma-separated, or all")
    ap.add_argument("--self-test", action="store_true", help="run the checker on a small fake tree")
    a = ap.parse_args(argv)
    if a.self_test:
        return self_test()
    if a.graph:
        print_graph(a.root)
        return 0
    ids = {r["id"] for r in RULES}
    show = ids if a.show == "all" else {int(x) for x in a.show.split(",") if x.strip()}
    if show - ids:
        ap.error(f"no rule {sorted(show - ids)}")
    return run(a.root, {r["id"] for r in RULES if r["enforced"]}, show)


if __name__ == "__main__":
    sys.exit(main())
