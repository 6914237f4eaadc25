"""The cost of `shock demo`'s first run: every Numba compilation (in this process and in
its workers), its wall and CPU time, and the CPU time of the whole job.

    SHOCK_KERNEL_DIR=/tmp/k NUMBA_CACHE_DIR=/tmp/n python benchmarks/first_run.py [--cold] [-o OUT]

--cold empties both folders first (they must be given, so that no one else's cache is
touched). Prints one line per compiled kernel configuration (CPU seconds summed over
its entry points, and how many processes compiled it), then the job's wall time, its
CPU time (this process and its children) and the load average. On a shared machine
the wall time follows the load; the CPU times much less.
"""
from __future__ import annotations

import argparse
import collections
import os
import re
import shutil
import sys
import time

from numba.core import event


class _Compiles(event.Listener):
    """Outermost compilations of this process (a compile calls others)."""

    def __init__(self, log):
        self.log, self.depth = log, 0

    def on_start(self, ev):
        if self.depth == 0:
            self.t, self.c = time.perf_counter(), time.process_time()
        self.depth += 1

    def on_end(self, ev):
        self.depth -= 1
        if self.depth == 0:
            fn = ev.data["dispatcher"].py_func
            with open(self.log, "a") as fh:
                fh.write(f"{os.getpid()} {fn.__module__} {fn.__name__} "
                         f"{time.perf_counter() - self.t:.2f} "
                         f"{time.process_time() - self.c:.2f}\n")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cold", action="store_true", help="empty both caches first")
    ap.add_argument("-o", "--out", default="results/first_run", help="the demo's output")
    args = ap.parse_args()
    kdir, ndir = os.environ.get("SHOCK_KERNEL_DIR"), os.environ.get("NUMBA_CACHE_DIR")
    if args.cold:
        if not (kdir and ndir):
            ap.error("--cold needs SHOCK_KERNEL_DIR and NUMBA_CACHE_DIR")
        shutil.rmtree(kdir, ignore_errors=True)
        shutil.rmtree(ndir, ignore_errors=True)
    shutil.rmtree(args.out, ignore_errors=True)
    log = os.path.abspath(args.out) + ".compiles"
    if os.path.exists(log):
        os.remove(log)
    event.register("numba:compile", _Compiles(log))
    import shock_cli

    t0 = time.perf_counter()
    status = shock_cli.main(["demo", "-o", args.out])
    wall = time.perf_counter() - t0
    cpu = collections.defaultdict(float)
    procs = collections.defaultdict(set)
    for line in open(log) if os.path.exists(log) else ():
        pid, mod, _fn, _w, c = line.split()
        key = re.sub(r"^_shock_kernel_(.*)_[0-9a-f]{12}$", r"\1", mod)
        cpu[key] += float(c)
        procs[key].add(pid)
    for key in sorted(cpu):
        print(f"compiled {key}: {cpu[key]:.1f} s CPU in {len(procs[key])} process(es)")
    t = os.times()
    total = t.user + t.system + t.children_user + t.children_system
    print(f"wall {wall:.1f} s; CPU {total:.1f} s (compiling {sum(cpu.values()):.1f} s); "
          f"load average {' '.join(f'{x:.1f}' for x in os.getloadavg())}")
    return status


if __name__ == "__main__":
    sys.exit(main())
