#!/usr/bin/env python3
"""Import cycles between the files of the Rust crates (issue 26's check).

Reads every `use crate::…`, `use super::…`, `use self::…` and `use child::…` line (and such
paths in code) of each crate under src/, fmu/ and harness/, maps each to the file of the module
it names, and prints every cycle among files (strongly connected components of more than one
file). A module's `mod.rs` is the module's file. A module's `pub use` of its own submodules is
its facade and does not count; every other import does, re-exports to elsewhere included. Exit status 1 when
there is a cycle, so CI or a developer can run it: `python3 scripts/module_cycles.py`.
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CRATES = [d for d in ["src", "fmu/src", "fmu/fmi/src", "fmu/controller/src", "harness/src",
                      "harness/plants/src", "harness/plant-fmu/src", "models/conventions/src",
                      "torch/src"]
          if os.path.isdir(os.path.join(ROOT, d))]


def module_files(crate_dir):
    """Module path (tuple) → file, for one crate."""
    mods = {}
    for dirpath, _, files in os.walk(crate_dir):
        for f in files:
            if not f.endswith(".rs"):
                continue
            rel = os.path.relpath(os.path.join(dirpath, f), crate_dir)
            parts = rel[:-3].split(os.sep)
            if parts[-1] in ("mod", "lib", "main"):
                parts = parts[:-1]
            mods[tuple(parts)] = os.path.join(dirpath, f)
    return mods


def resolve(mods, path, exports):
    """The file that defines what `path` names: the longest module prefix that is a file, or,
    where that module re-exports the next name from a submodule (its facade), that file."""
    for n in range(len(path), -1, -1):
        key = tuple(path[:n])
        if key in mods:
            f = mods[key]
            if n < len(path) and path[n] in exports.get(f, {}):
                return exports[f][path[n]]
            return f
    return None


def facade_exports(mods):
    """file → {name: defining file} for each module's `pub use child::…` re-exports."""
    out = {}
    for mod, f in mods.items():
        text = re.sub(r"//[^\n]*", "", open(f, encoding="utf-8").read())
        names = {}
        for m in re.finditer(r"^\s*pub(?:\([^)]*\))?\s+use\s+(?:self::)?([^;]*);", text, re.M):
            body = m.group(1)
            head = body.split("::")[0].strip()
            child = tuple(list(mod) + [head])
            if child not in mods:
                continue
            inner = body[len(head):]
            group = re.search(r"\{([^}]*)\}", inner)
            items = group.group(1).split(",") if group else [inner.split("::")[-1]]
            for item in items:
                item = item.strip()
                if not item:
                    continue
                name = item.split(" as ")[-1].split("::")[-1].strip()
                sub = [x for x in item.split(" as ")[0].split("::") if x]
                target = list(child) + (sub[:-1] if group else [x for x in inner.split("::") if x][:-1])
                names[name] = resolve(mods, target, {}) or mods[child]
        out[f] = names
    return out


PATH = re.compile(r"\b(crate|super|self)((?:::\w+)+)")
GROUP = re.compile(r"\b(crate|super|self)((?:::\w+)*)::\{([^}]*)\}")
BARE = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?use\s+(\w+)((?:::\w+)*)", re.M)


def base_of(kind, self_path, segs):
    """The module path an import names: `crate::`, `super::` (any number) or `self::`."""
    if kind == "crate":
        return list(segs)
    base = list(self_path)
    if kind == "super":
        base = base[:-1]
        while segs and segs[0] == "super":
            segs = segs[1:]
            base = base[:-1]
    return base + list(segs)


def facade(mods, self_path):
    """Drops a `pub use` line when everything it names lies below `self_path`."""
    def drop(m):
        line = m.group(0)
        body = re.sub(r"^\s*pub(?:\([^)]*\))?\s+use\s+(?:self::)?", "", line).rstrip(";")
        head = body.split("::")[0].strip("{ ")
        below = head not in ("crate", "super") and tuple(self_path + [head]) in mods
        return "" if below else line
    return drop


def edges_of(crate_dir):
    mods = module_files(crate_dir)
    exports = facade_exports(mods)
    edges = {}
    for mod, f in mods.items():
        text = open(f, encoding="utf-8").read()
        # Drop comments and the test module (tests may import their parent).
        text = re.sub(r"//[^\n]*", "", text)
        text = re.split(r"#\[cfg\(test\)\]\s*mod tests", text)[0]
        self_path = list(mod)
        # A module's re-exports of its own submodules are its facade, not a dependency.
        text = re.sub(r"^\s*pub(?:\([^)]*\))?\s+use\s+(?:self::)?[^;]*;", facade(mods, self_path), text,
                      flags=re.M)
        targets = []
        for m in PATH.finditer(text):
            targets.append(base_of(m.group(1), self_path, m.group(2).strip(":").split("::")))
        for m in GROUP.finditer(text):
            prefix = [s for s in m.group(2).split("::") if s]
            for item in m.group(3).split(","):
                segs = [s for s in item.strip().split("::") if s and s != "self"]
                targets.append(base_of(m.group(1), self_path, prefix + segs))
        # `use child::…` of a module declared in this file.
        for m in BARE.finditer(text):
            name = m.group(1)
            if name in ("crate", "super", "self", "std", "core", "alloc"):
                continue
            if tuple(self_path + [name]) in mods:
                rest = [s for s in m.group(2).split("::") if s]
                targets.append(self_path + [name] + rest)
        out = set()
        for target in targets:
            t = resolve(mods, target, exports)
            if t and t != f:
                out.add(t)
        edges[f] = out
    return edges


def cycles(edges):
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in edges:
        if v not in index:
            visit(v)
    return out


def top_module(crate_dir, f):
    """The crate's top-level module a file belongs to (the crate root for lib.rs)."""
    rel = os.path.relpath(f, crate_dir).split(os.sep)
    return rel[0][:-3] if rel[0].endswith(".rs") else rel[0]


def main():
    found = 0
    for crate in CRATES:
        crate_dir = os.path.join(ROOT, crate)
        edges = edges_of(crate_dir)
        for comp in cycles(edges):
            found += 1
            print(f"{crate}: files " + " ↔ ".join(os.path.relpath(f, ROOT) for f in comp))
        # The same between the crate's top-level modules (e.g. agent ↔ task).
        top = {}
        for f, outs in edges.items():
            a = top_module(crate_dir, f)
            if a in ("lib", "main"):
                continue
            for g in outs:
                b = top_module(crate_dir, g)
                if b != a and b not in ("lib", "main"):
                    top.setdefault(a, set()).add(b)
        for comp in cycles(top):
            found += 1
            print(f"{crate}: modules " + " ↔ ".join(comp))
    print(f"{found} cycle(s)" if found else "no cycles between files")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
