"""What the Python tests share: a check that prints PASS or FAIL and counts it (every check of a
test program is counted, and scripts/summarize.py adds the counts up), the hydroshell command
run with its output captured, a config file written into a test folder."""
import os
import subprocess
import time

results = {"passed": 0, "failed": 0}


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what, flush=True)
    results["passed" if ok else "failed"] += 1
    return ok


def run(exe, *args, cwd=None, timeout=900, **kw):
    """`exe args...`, its stdout and stderr captured as text (undecodable bytes replaced)."""
    return subprocess.run([exe, *args], capture_output=True, text=True, errors="replace", cwd=cwd, timeout=timeout,
                          **kw)


def write(d, name, text):
    """text into d/name (its folder made), the path returned."""
    p = os.path.join(d, name)
    os.makedirs(os.path.dirname(p), exist_ok=True)
    with open(p, "w") as f:
        f.write(text)
    return p


def wait_for(proc, marker, limit=300):
    """Reads proc's stderr line by line until one holds marker (True), it ends or limit seconds
    pass (False)."""
    t0 = time.time()
    while time.time() - t0 < limit:
        line = proc.stderr.readline()
        if not line:
            return False
        if marker in line:
            return True
    return False
