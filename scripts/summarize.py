#!/usr/bin/env python3
"""Summarises meson test logs (testlog.json): one line per test program, then the failing
checks, then 'N passed, N failed' as the last line. Exit status 1 if anything failed."""
import json
import sys


def main(paths):
    passed = failed = 0
    failures = []
    for path in paths:
        build = path.split("/")[0]
        try:
            with open(path) as f:
                records = [json.loads(line) for line in f if line.strip()]
        except OSError as e:
            print(f"{build}: cannot read {path}: {e}")
            failed += 1
            continue
        for r in records:
            out = r.get("stdout", "") or ""
            lines = out.splitlines()
            p = sum(1 for l in lines if l.startswith("PASS "))
            fl = [l for l in lines if l.startswith("FAIL ")]
            ok = r.get("result") == "OK"
            f = len(fl)
            if not ok and f == 0:
                f = 1
                fl = [f"FAIL {r.get('name')}: {r.get('result')} (exit {r.get('returncode')})"]
                fl += ["     " + l for l in (out + (r.get("stderr") or "")).splitlines()[-15:]]
            if ok and p == 0 and f == 0:
                p = 1  # a program without checks (benchmark smoke run) counts once
            passed += p
            failed += f
            print(f"{build:15s} {r.get('name'):34s} {r.get('result'):8s} {p:4d} passed {f:3d} failed"
                  f"  {r.get('duration', 0):.2f}s")
            failures += [f"{build}/{r.get('name')}: {l}" for l in fl]
    for l in failures:
        print(l)
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
