#!/usr/bin/python3
"""The include graph of src/ from its `#include "..."` lines, its import circles and the includes
against the layers' order.

Usage: scripts/include_graph.py [--root DIR] [--allow-known] [--quiet]

Prints
  - the file-level edge list: every `#include "..."` of a file under src/ (and of the public
    headers they reach), resolved as the compiler does (the including file's folder, then
    include/, src/core/, src/io/; a generated header by its `.in` file);
  - the module-level summary: how many includes go from each module to each other, where a
    module is a folder (src/core, src/cli, and each folder of src/io: io/search, io/study,
    io/config, io/store, io/batch, io/maps), and a public header of include/hydroshell/ belongs
    to core when include/hydroshell/hydroshell.h reaches it, else to the module whose files
    define most of what it declares (io.h, the I/O layer's umbrella, is io);
  - the import circles: two .c files A and B of src/ of which each uses (names) a function or
    object that the other defines and that a header it includes declares (A.c includes B's
    header and B.c includes A's, a header being B's when it declares what B.c defines);
  - the includes against the modules' order (RANK): a module includes only its own headers and
    those of modules below it, core < io/search < io/study < io/config, io/store < io/batch <
    io/maps < io < cli; an include of a module of the same rank (io/config and io/store) is
    "sideways", one of a higher rank "upward", and both fail.
Exits 1 when it finds a circle or an upward include (with --allow-known, one not in KNOWN), else 0.
--quiet prints the findings only. Standard library only (Debian's /usr/bin/python3)."""
import argparse
import os
import re
import sys
from collections import defaultdict

# Circles allowed with --allow-known while one is being broken up (pairs of .c files); none
# today: the tree has no circle, and lint fails on any.
KNOWN = set()
# The modules, each a folder, and their order: a module includes only its own headers and
# those of modules below it (a lower rank); two of one rank (config, store) include neither
# the other. io is the I/O layer's umbrella header (io.h), and a file of src/io/ outside the
# folders.
RANK = {"core": 0, "io/search": 1, "io/study": 2, "io/config": 3, "io/store": 3, "io/batch": 4, "io/maps": 5,
        "io": 6, "cli": 7}
LAYERS = tuple(RANK)
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
IDENT = re.compile(r"[A-Za-z_]\w*")


def strip_c(text):
    """The text without comments, string and character literals (kept as blanks), and with
    preprocessor lines blanked, so that braces and names are those of the code."""
    out = re.sub(r'/\*.*?\*/|//[^\n]*|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'',
                 lambda m: " " if not m.group(0).startswith("/*") else re.sub(r"[^\n]", " ", m.group(0)),
                 text, flags=re.S)
    lines = out.split("\n")
    cont = False
    for i, line in enumerate(lines):
        if cont or line.lstrip().startswith("#"):
            cont = line.rstrip().endswith("\\")
            lines[i] = ""
    return "\n".join(lines)


def top_level(code):
    """The file-scope statements of the code, each (text with its brace blocks emptied, whether
    it is a function definition or has an initialiser)."""
    stmts, depth, start, head, body = [], 0, 0, "", False
    flat = []
    for i, c in enumerate(code):
        if c == "{":
            if depth == 0:
                head = code[start:i]
                flat.append(head + "{}")
            depth += 1
        elif c == "}":
            depth -= 1
            if depth == 0:
                if head.rstrip().endswith(")"):
                    # a function's body ends its definition
                    stmts.append(("".join(flat), True))
                    flat, start = [], i + 1
                else:
                    body = body or head.rstrip().endswith("=")
                    start = i + 1
        elif c == ";" and depth == 0:
            flat.append(code[start:i])
            stmts.append(("".join(flat), body or "=" in code[start:i]))
            flat, start, body = [], i + 1, False
    return stmts


def declared_name(stmt):
    """The name a file-scope statement declares or defines (a function: the name before its
    parameter list; an object: the last name before its initialiser), and whether it is static;
    None for types and anything else."""
    s = " ".join(stmt.split())
    if not s or re.match(r"^(typedef\b|(struct|enum|union)\s+\w*\s*\{\}\s*$)", s):
        return None
    static = re.search(r"\bstatic\b", s) is not None
    left = s.split("=")[0]
    if "(" in left:
        m = re.search(r"([A-Za-z_]\w*)\s*\(", left)
        return (m.group(1), static) if m else None
    m = re.search(r"([A-Za-z_]\w*)\s*(?:\[[^\]]*\]\s*)*$", left.strip())
    return (m.group(1), static) if m and len(IDENT.findall(left)) > 1 else None


class Tree:
    def __init__(self, root):
        self.root = root
        self.files = []
        for top in ("src", "include"):
            for d, _, names in os.walk(os.path.join(root, top)):
                for n in sorted(names):
                    if n.endswith((".c", ".h", ".h.in")):
                        self.files.append(os.path.relpath(os.path.join(d, n), root))
        self.files.sort()
        self.text = {}
        for f in self.files:
            with open(os.path.join(root, f), encoding="utf-8", errors="replace") as fh:
                self.text[f] = fh.read()
        self.edges = {}  # file -> [(included file or None, as written)]
        self.unresolved = []
        for f in self.files:
            self.edges[f] = []
            for name in INCLUDE.findall(self.text[f]):
                target = self.resolve(f, name)
                self.edges[f].append((target, name))
                if target is None:
                    self.unresolved.append((f, name))
        self.code = {f: strip_c(t) for f, t in self.text.items()}

    def resolve(self, src, name):
        for d in (os.path.dirname(src), "include", "src/core", "src/io"):
            for cand in (os.path.normpath(os.path.join(d, name)), os.path.normpath(os.path.join(d, name)) + ".in"):
                if cand in self.text:
                    return cand
        # a header the build generates from its .in file, included from another folder (the
        # build folder of the generating one is on the include path)
        gen = [f for f in self.files if f.endswith(".in") and os.path.basename(f) == name + ".in"]
        return gen[0] if len(gen) == 1 else None

    def reach(self, f):
        """Every header f includes, directly or through other headers."""
        seen, todo = set(), [f]
        while todo:
            for t, _ in self.edges.get(todo.pop(), []):
                if t and t not in seen:
                    seen.add(t)
                    todo.append(t)
        return seen

    def module(self, f):
        parts = f.split("/")
        if parts[0] == "src" and len(parts) > 3 and parts[1] == "io":
            return "io/" + parts[2]
        if parts[0] == "src" and len(parts) > 2:
            return parts[1]
        if f.startswith("include/hydroshell/"):
            top = "include/hydroshell/"
            if f in self.reach(top + "hydroshell.h") | {top + "hydroshell.h"}:
                return "core"
            if f == top + "io.h":
                return "io"
            # the module whose files define most of what it declares
            defines, declares = self.symbols()
            votes = defaultdict(int)
            for c, names in defines.items():
                n = len(names & declares.get(f, set()))
                if n and c.startswith("src/"):
                    votes[self.module(c)] += n
            if votes:
                return max(sorted(votes), key=lambda m: votes[m])
            base = os.path.basename(f).split(".")[0]
            for c in self.files:
                if c.startswith("src/") and os.path.basename(c) == base + ".c":
                    return self.module(c)
            if f in self.reach(top + "io.h"):
                return "io"
        return "?"

    def symbols(self):
        """Per .c file of src/: the names it defines (not static); per header: the names it
        declares (functions and extern objects)."""
        if getattr(self, "_symbols", None):
            return self._symbols
        defines, declares = defaultdict(set), defaultdict(set)
        for f in self.files:
            is_c = f.endswith(".c")
            for head, body in top_level(self.code[f]):
                got = declared_name(head)
                if not got:
                    continue
                name, static = got
                if is_c and body and not static:
                    defines[f].add(name)
                elif is_c and not body and not static and "extern" not in head.split() and "(" not in head:
                    defines[f].add(name)  # an object defined without an initialiser
                elif not is_c and not static and ("(" in head or "extern" in head.split()):
                    declares[f].add(name)
        self._symbols = (defines, declares)
        return defines, declares

    def uses(self):
        """Per .c file of src/: which other .c files it depends on, and through which header and
        names: A uses B when A names something that a header A reaches declares and B defines."""
        defines, declares = self.symbols()
        owner = defaultdict(set)
        for f, names in defines.items():
            for n in names:
                owner[n].add(f)
        dep = defaultdict(dict)  # A -> B -> [(header, name)]
        for a in self.files:
            if not (a.startswith("src/") and a.endswith(".c")):
                continue
            words = set(IDENT.findall(self.code[a]))
            for h in sorted(self.reach(a)):
                for n in sorted(declares.get(h, set()) & words):
                    for b in owner.get(n, ()):
                        if b != a and n not in defines[a]:
                            dep[a].setdefault(b, []).append((h, n))
        return dep


def main(argv):
    ap = argparse.ArgumentParser(prog="include_graph.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."),
                    help="the source tree (default: this script's project)")
    ap.add_argument("--allow-known", action="store_true", help="the circles in KNOWN do not fail")
    ap.add_argument("--quiet", action="store_true", help="print the findings only")
    args = ap.parse_args(argv)
    root = os.path.abspath(args.root)
    if not os.path.isdir(os.path.join(root, "src")):
        print(f"include_graph: {root}: no src/ folder", file=sys.stderr)
        return 2
    t = Tree(root)
    mods = {f: t.module(f) for f in t.files}
    shown = [f for f in t.files if f.startswith("src/")]
    shown += sorted({h for f in shown for h in t.reach(f) if not h.startswith("src/")})

    if not args.quiet:
        print("# file-level include graph: FILE -> INCLUDED (module of each)")
        for f in shown:
            for target, name in t.edges[f]:
                print(f"{f} -> {target or name + ' (not found)'}  [{mods[f]} -> {mods.get(target, '?')}]")
        print("\n# module-level summary: FROM -> TO: includes")
        count = defaultdict(int)
        for f in shown:
            for target, _ in t.edges[f]:
                if target:
                    count[(mods[f], mods[target])] += 1
        for (a, b), n in sorted(count.items()):
            print(f"{a} -> {b}: {n}")
        print()

    failed = 0
    upward = []
    for f in shown:
        a = mods[f]
        for target, _ in t.edges[f]:
            b = mods.get(target)
            if a in RANK and b in RANK and a != b and RANK[b] >= RANK[a]:
                upward.append((f, target, a, b))
    for f, target, a, b in upward:
        print(f"{'upward' if RANK[b] > RANK[a] else 'sideways'} include: {f} ({a}) includes {target} ({b})")
        failed += 1

    dep = t.uses()
    circles = sorted({tuple(sorted((a, b))) for a in dep for b in dep[a] if a in dep.get(b, {})})
    for a, b in circles:
        def via(x, y):
            hs = defaultdict(list)
            for h, n in dep[x][y]:
                hs[h].append(n)
            return "; ".join(f"{os.path.basename(h)}: {', '.join(ns[:3])}{' ...' if len(ns) > 3 else ''}"
                             for h, ns in sorted(hs.items()))
        known = (a, b) in KNOWN
        tag = "known circle (allowed)" if known and args.allow_known else "circle"
        print(f"{tag}: {a} <-> {b}\n  {os.path.basename(a)} uses {os.path.basename(b)} through {via(a, b)}\n"
              f"  {os.path.basename(b)} uses {os.path.basename(a)} through {via(b, a)}")
        if not (known and args.allow_known):
            failed += 1
    for f, name in t.unresolved:
        if f.startswith("src/"):
            print(f"note: {f}: #include \"{name}\" not found in the tree")
    gone = sorted(KNOWN - set(circles)) if os.path.normpath(root) == os.path.normpath(
        os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")) else []
    for a, b in gone:
        print(f"note: the known circle {a} <-> {b} is gone: remove it from KNOWN in scripts/include_graph.py")
    print(f"{len(circles)} circle{'s' if len(circles) != 1 else ''}"
          f" ({sum(1 for c in circles if c in KNOWN)} known), {len(upward)} upward include{'s' if len(upward) != 1 else ''}"
          f": {'FAIL' if failed else 'ok'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
