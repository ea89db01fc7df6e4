#!/usr/bin/python3
"""scripts/include_graph.py on small temporary trees and on this one: a circle between two .c
files (each using what the other defines through the other's header) is reported and fails,
--allow-known too; an include without a use is no circle; a core file including an io header
and an io file including a cli header are upward includes that fail; a clean tree passes with
its edge list and module summary; this tree has no circle and no upward include. Prints
PASS/FAIL lines.

Usage: test_include_graph.py"""
import os
import shutil
import subprocess
import sys
import tempfile

from hstest import check, results

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts", "include_graph.py")



def tree(d, files):
    for name, text in files.items():
        p = os.path.join(d, name)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        with open(p, "w") as f:
            f.write(text)
    return d


def graph(*args):
    r = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True, timeout=120)
    return r, r.stdout + r.stderr


def why(r, out, ok):
    return "" if ok else f" (exit {r.returncode}: {out.strip()[-400:]})"


HEADERS = {
    "include/hydroshell/hydroshell.h": '#include "hydroshell/params.h"\n',
    "include/hydroshell/params.h": "int hs_params_check(double x);\n",
    "include/hydroshell/io.h": '#include "hydroshell/hydroshell.h"\n#include "hydroshell/study.h"\n',
    "include/hydroshell/study.h": "struct hs_study;\nint hs_study_load(const char *path);\n",
    "src/core/params.c": '#include "hydroshell/params.h"\nint hs_params_check(double x) { return x > 0; }\n',
    "src/io/config.c": '#include "hydroshell/io.h"\n/* hs_params_check( in a comment is no use */\n'
                       "int hs_study_load(const char *path) { return hs_params_check(path != 0); }\n",
    "src/cli/main.c": '#include "hydroshell/io.h"\nint main(void) { return hs_study_load("x"); }\n',
}

CIRCLE = {
    "src/io/a.h": "int hsi_a(int x);\n",
    "src/io/b.h": "extern const int hsi_b_table[3];\nint hsi_b(int x);\n",
    "src/io/a.c": '#include "a.h"\n#include "b.h"\nint hsi_a(int x) { return hsi_b(x) + 1; }\n',
    "src/io/b.c": '#include "a.h"\n#include "b.h"\nconst int hsi_b_table[3] = {1, 2, 3};\n'
                  "static int twice(int x) { return 2 * x; }\n"
                  "int hsi_b(int x) { return x > 0 ? hsi_a(twice(x) - 1) : hsi_b_table[0]; }\n",
}


def main():
    tmp = tempfile.mkdtemp(prefix="hs_graph_")
    try:
        check(os.access(SCRIPT, os.X_OK), "scripts/include_graph.py exists and is executable")

        clean = tree(os.path.join(tmp, "clean"), HEADERS)
        r, out = graph("--root", clean)
        ok = r.returncode == 0 and "src/io/config.c -> include/hydroshell/io.h  [io -> io]" in out \
            and "include/hydroshell/io.h -> include/hydroshell/hydroshell.h  [io -> core]" in out \
            and "cli -> io: 1" in out and "circle" not in out.replace("0 circles", "")
        check(ok, "a clean tree: exit 0, its file-level edges (with modules) and module summary" + why(r, out, ok))

        circ = tree(os.path.join(tmp, "circle"), {**HEADERS, **CIRCLE})
        for extra in ([], ["--allow-known"]):
            r, out = graph("--root", circ, "--quiet", *extra)
            ok = r.returncode == 1 and "circle: src/io/a.c <-> src/io/b.c" in out and "b.h: hsi_b" in out \
                and "a.h: hsi_a" in out
            check(ok, f"a circle between a.c and b.c is reported with the headers and names, exit 1 "
                      f"{' '.join(extra)}" + why(r, out, ok))

        # b.c includes a.h but uses nothing of it (the comment and the string do not count)
        one_way = dict(CIRCLE)
        one_way["src/io/b.c"] = '#include "a.h"\n#include "b.h"\n/* hsi_a() */\nconst char *n = "hsi_a";\n' \
                                "int hsi_b(int x) { return x; }\n"
        d = tree(os.path.join(tmp, "one_way"), {**HEADERS, **one_way})
        r, out = graph("--root", d, "--quiet")
        ok = r.returncode == 0 and "<->" not in out
        check(ok, "an include without a use (a name only in a comment or a string) is no circle" + why(r, out, ok))

        up = dict(HEADERS)
        up["src/core/params.c"] = '#include "hydroshell/params.h"\n#include "hydroshell/study.h"\n' \
                                  "int hs_params_check(double x) { return x > 0; }\n"
        up["src/cli/cli.h"] = "int hs_cli_info(const char *path);\n"
        up["src/io/config.c"] = HEADERS["src/io/config.c"] + '#include "../cli/cli.h"\n'
        d = tree(os.path.join(tmp, "upward"), up)
        r, out = graph("--root", d, "--quiet", "--allow-known")
        ok = r.returncode == 1 and \
            "upward include: src/core/params.c (core) includes include/hydroshell/study.h (io)" in out and \
            "upward include: src/io/config.c (io) includes src/cli/cli.h (cli)" in out
        check(ok, "core including an io header and io including a cli header: upward includes, exit 1"
              + why(r, out, ok))

        # the folders of src/io: config and store are of one rank, store is below batch
        folders = dict(HEADERS)
        folders["src/io/store/family.h"] = "int hsi_lock(int x);\n"
        folders["src/io/store/family.c"] = '#include "family.h"\nint hsi_lock(int x) { return x; }\n'
        folders["src/io/batch/batch_impl.h"] = "int hsi_batch(int x);\n"
        folders["src/io/batch/batch.c"] = '#include "batch_impl.h"\n#include "store/family.h"\n' \
                                          "int hsi_batch(int x) { return hsi_lock(x); }\n"
        folders["src/io/config/reader.c"] = '#include "store/family.h"\nint hsi_reader(int x) { return hsi_lock(x); }\n'
        folders["src/io/store/output.c"] = '#include "batch/batch_impl.h"\nint hsi_out(int x) { return hsi_batch(x); }\n'
        d = tree(os.path.join(tmp, "folders"), folders)
        r, out = graph("--root", d, "--quiet")
        ok = r.returncode == 1 and \
            "sideways include: src/io/config/reader.c (io/config) includes src/io/store/family.h (io/store)" in out and \
            "upward include: src/io/store/output.c (io/store) includes src/io/batch/batch_impl.h (io/batch)" in out \
            and "src/io/batch/batch.c" not in out
        check(ok, "src/io's folders: config including a store header is sideways, store including a batch one "
                  "upward, batch including a store one allowed; exit 1" + why(r, out, ok))

        r, out = graph("--quiet")
        ok = r.returncode == 0 and "0 circles" in out and "0 upward includes" in out
        check(ok, "this tree: no circle, no upward include, exit 0" + why(r, out, ok))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"include_graph: {results['passed']} passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
