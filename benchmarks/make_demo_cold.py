"""A new user's first `make demo`, timed line by line: a fresh clone of this repository
(its committed HEAD) in a temporary folder, no `.venv`, empty kernel and Numba caches;
then, with `--warm`, the same `make demo` again in that clone. Prints each output line
with its time, then the wall time (venv and demo apart), the CPU time of everything it
ran, and the longest silence (the longest time between two output lines).

    python benchmarks/make_demo_cold.py [--python python3.11] [--warm] [--keep DIR]

The packages come from whatever index pip is configured with, so a download adds its
own time. Measure on a quiet machine: the wall time follows the load.
"""
from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def timed_make(clone: Path, env: dict, python: str) -> dict:
    """Run `make demo` in `clone`, print each line with its time; returns the times."""
    t0 = time.perf_counter()
    last = t0
    longest, demo_start = 0.0, None
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.Popen(["make", "demo", f"PYTHON={python}"], cwd=clone, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            bufsize=1)
    for line in proc.stdout:
        now = time.perf_counter()
        longest = max(longest, now - last)
        if demo_start is None and "bin/shock demo" in line:
            demo_start = now
        print(f"{now - t0:7.1f} (+{now - last:5.1f}) {line}", end="", flush=True)
        last = now
    proc.wait()
    end = time.perf_counter()
    longest = max(longest, end - last)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return {"status": proc.returncode, "wall_s": end - t0,
            "venv_s": (demo_start or t0) - t0, "demo_s": end - (demo_start or t0),
            "user_s": after.ru_utime - before.ru_utime,
            "sys_s": after.ru_stime - before.ru_stime, "longest_silence_s": longest}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--python", default="python3.11", help="the Python that makes .venv")
    ap.add_argument("--warm", action="store_true", help="then run make demo again")
    ap.add_argument("--keep", default=None, help="clone into this (new) folder and keep it")
    args = ap.parse_args(argv)
    if shutil.which("make") is None or shutil.which(args.python) is None:
        print(f"make_demo_cold: needs make and {args.python} on PATH", file=sys.stderr)
        return 2
    work = Path(args.keep or tempfile.mkdtemp(prefix="make_demo_cold_"))
    if args.keep and work.exists():
        print(f"make_demo_cold: {work} exists; give a new folder", file=sys.stderr)
        return 2
    clone = work / "clone"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=clone,
                          capture_output=True, text=True).stdout.strip()
    env = {**os.environ, "SHOCK_KERNEL_DIR": str(work / "kernels"),
           "NUMBA_CACHE_DIR": str(work / "numba")}
    env.pop("VIRTUAL_ENV", None)
    results = {}
    try:
        print(f"# cold make demo of {head} in {clone} (load average {os.getloadavg()[0]:.2f})")
        results["cold"] = timed_make(clone, env, args.python)
        if args.warm and results["cold"]["status"] == 0:
            shutil.rmtree(clone / "results", ignore_errors=True)
            print(f"# warm make demo (load average {os.getloadavg()[0]:.2f})")
            results["warm"] = timed_make(clone, env, args.python)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    for name, r in results.items():
        print(f"{name}: exit {r['status']}, wall {r['wall_s']:.1f} s (venv {r['venv_s']:.1f} s, "
              f"demo {r['demo_s']:.1f} s), CPU user {r['user_s']:.1f} s sys {r['sys_s']:.1f} s, "
              f"longest silence {r['longest_silence_s']:.1f} s")
    return 0 if all(r["status"] == 0 for r in results.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
