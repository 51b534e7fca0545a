"""granwall's event engine against Smallenburg's EDMD ("Single"), alternated at each N.

Both codes simulate elastic smooth hard spheres at nu = 0.30 without a thermostat, at the same
N (EDMD's FCC start needs N = 4 k^3: each size asked for is rounded to the nearest such N, and
granwall runs that N too), pinned to the same core. Each pair of runs is one granwall run and
one EDMD run back to back; a ratio is granwall's collisions per CPU second over EDMD's in the
same pair, so that the drift of a shared VM cancels as far as it can. Usage::

    python benchmarks/compare_edmd.py EDMD_CHECKOUT [N ...] [--repeats R] [--seconds S]
        [--interleave]

EDMD_CHECKOUT is a clone of https://github.com/FSmallenburg/EDMD (its code is not part of
granwall). EDMD is built with its own flags (``gcc -Ofast -funroll-loops -march=native``)
with only its state changed, as in ``reference_edmd.sh``. Its rate excludes its start (FCC
lattice, cell and neighbour lists, first predictions), measured by a run of zero length and
subtracted; granwall's excludes its start and compilation in the same way
(``bench_event.py``: CPU time of ``advance`` calls only, less the time of the rebuild of
every list and the calendar with which each call starts; the rate with the rebuilds is
printed too). Prints one line per pair and, per N, the median ratio with its
spread (smallest and largest), then how the cost per collision grows with N for both codes.
With ``--interleave`` the pairs run in rounds, one pair of every N per round, and the growth
is also given round by round: on a shared VM the state of the memory system drifts over the
minutes between the sizes, and it moves the largest N far more than the smallest, whose
arrays sit in the caches. Never asserts on time.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
#: collisions per particle per unit time of EDMD's state (kT = 1, nu = 0.30), to size its runs
EDMD_COLLISION_RATE = 5.0
#: the edits of EDMD's settings, as in reference_edmd.sh; nothing else in its code is changed
EDMD_SETTINGS = {
    r"^double maxtime = [0-9.]*;": "double maxtime = {maxtime};",
    r"^int initialconfig = [01];": "int initialconfig = 1;",
    r"^double packfrac = [0-9.]*;": "double packfrac = 0.30;",
    r"^int N = [0-9]*;": "int N = {n};",
    r"^const int usethermostat = [01];": "const int usethermostat = 0;",
    r"^int makesnapshots = [01];": "int makesnapshots = 0;",
}


def fcc_size(n: int) -> int:
    """The N = 4 k^3 closest to n (EDMD's FCC start fills a cube of k^3 unit cells)."""
    k = max(1, round((n / 4.0) ** (1.0 / 3.0)))
    return 4 * k**3


def pinned() -> list[str]:
    return ["taskset", "-c", "0"] if shutil.which("taskset") else []


def build_edmd(src: Path, n: int, maxtime: float, where: Path) -> Path:
    """Compile EDMD for N = n and a run of simulated time maxtime; returns the executable."""
    where.mkdir(parents=True, exist_ok=True)
    for f in ("Single/mdSingle.c", "Single/mdSingle.h", "Grow/mt19937ar.c"):
        shutil.copy(src / f, where)
    code = (where / "mdSingle.c").read_text()
    for pattern, line in EDMD_SETTINGS.items():
        code, count = re.subn(pattern, line.format(maxtime=repr(float(maxtime)), n=n), code,
                              count=1, flags=re.M)
        if count != 1:
            sys.exit(f"compare_edmd: could not change '{pattern}' in {src}/Single/mdSingle.c")
    (where / "mdSingle.c").write_text(code)
    exe = where / "md"
    subprocess.run(["gcc", "-Wall", "-Ofast", "-funroll-loops", "-march=native", "mdSingle.c",
                    "-o", "md", "-lm"], cwd=where, check=True, capture_output=True)
    return exe


def run_quiet(cmd: list[str], cwd: Path, env=None) -> str:
    """Run cmd to its end; returns its output (stdout and stderr)."""
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"compare_edmd: {' '.join(cmd)} failed ({proc.returncode}):\n"
                 f"{(proc.stdout + proc.stderr)[-2000:]}")
    return proc.stdout


def run_edmd(exe: Path) -> tuple[int, float]:
    """(collisions, CPU seconds) of one EDMD run."""
    before = os.times()
    out = run_quiet(pinned() + [str(exe)], exe.parent)
    after = os.times()
    cpu = (after.children_user - before.children_user) + (after.children_system
                                                          - before.children_system)
    found = re.findall(r"Collisions:\s*(\d+)", out)
    if not found:
        sys.exit(f"compare_edmd: no 'Collisions:' line in EDMD's output:\n{out[-2000:]}")
    return int(found[-1]), cpu


def run_granwall(n: int, seconds: float) -> dict:
    env = dict(os.environ, NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1")
    out = run_quiet(pinned() + [sys.executable, str(HERE / "bench_event.py"), str(n),
                                 "--seconds", str(seconds), "--no-default", "--json"], HERE,
                     env=env)
    return json.loads(out.strip().splitlines()[-1])[0]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("edmd", type=Path, help="a clone of FSmallenburg/EDMD")
    ap.add_argument("sizes", nargs="*", type=int, default=[4000, 32000, 256000, 1000000])
    ap.add_argument("--repeats", type=int, default=3, help="pairs of runs per N (default 3)")
    ap.add_argument("--seconds", type=float, default=8.0,
                    help="CPU seconds of each measured run (default 8)")
    ap.add_argument("--edmd-rate", type=float, default=4e5,
                    help="guess of EDMD's collisions/s, to size its runs (default 4e5)")
    ap.add_argument("--interleave", action="store_true",
                    help="run the pairs in rounds of one pair per N (growth per round)")
    args = ap.parse_args(argv)
    if not (args.edmd / "Single" / "mdSingle.c").is_file():
        print(f"compare_edmd: {args.edmd} is not a clone of FSmallenburg/EDMD "
              "(no Single/mdSingle.c)", file=sys.stderr)
        return 2
    if args.repeats < 1 or args.seconds <= 0:
        print("compare_edmd: --repeats must be >= 1 and --seconds > 0", file=sys.stderr)
        return 2
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        edmd = {}
        for asked in args.sizes:
            n = fcc_size(asked)
            # EDMD prints its collision count once per unit of time (writeinterval = 1), and
            # a run ends just after the first event past maxtime: a whole maxtime makes the
            # last count the run's
            maxtime = max(1, round(args.seconds * args.edmd_rate / (EDMD_COLLISION_RATE * n)))
            exe = build_edmd(args.edmd, n, maxtime, Path(tmp) / f"n{n}")
            start = build_edmd(args.edmd, n, 0.0, Path(tmp) / f"n{n}_start")
            edmd[n] = (exe, *run_edmd(start))  # EDMD's start, subtracted from every run
            results[n] = []
        order = ([(r, n) for r in range(args.repeats) for n in edmd] if args.interleave
                 else [(r, n) for n in edmd for r in range(args.repeats)])
        for r, n in order:
            exe, c0, t0 = edmd[n]
            g = run_granwall(n, args.seconds)
            c, t = run_edmd(exe)
            e_rate = (c - c0) / max(t - t0, 1e-9)
            ratio = g["loop_coll_per_s"] / e_rate
            results[n].append({"granwall": g["loop_coll_per_s"], "edmd": e_rate, "ratio": ratio,
                               "granwall_ns": g["loop_ns_per_coll"], "edmd_ns": 1e9 / e_rate,
                               "with_rebuilds": g["coll_per_s"], "edmd_start_s": t0})
            print(f"N = {n:8d}  pair {r + 1}: granwall {g['loop_coll_per_s']:.3e} /s "
                  f"({g['loop_ns_per_coll']:.0f} ns; {g['coll_per_s']:.3e} /s with its "
                  f"{g['advances']} rebuilds of {g['rebuild_s']:.2f} s), EDMD {e_rate:.3e} /s"
                  f" ({1e9 / e_rate:.0f} ns, start {t0:.1f} s excluded)  ratio {ratio:.2f}",
                  flush=True)
    print()
    print(f"{'N':>8s} {'ratio median':>12s} {'min':>6s} {'max':>6s} {'granwall ns':>12s} "
          f"{'EDMD ns':>8s}")
    for n, rows in results.items():
        ratios = [r["ratio"] for r in rows]
        print(f"{n:8d} {statistics.median(ratios):12.2f} {min(ratios):6.2f} {max(ratios):6.2f} "
              f"{statistics.median(r['granwall_ns'] for r in rows):12.0f} "
              f"{statistics.median(r['edmd_ns'] for r in rows):8.0f}")
    sizes = list(results)
    if len(sizes) > 1:
        lo, hi = sizes[0], sizes[-1]
        g = (statistics.median(r["granwall_ns"] for r in results[hi])
             / statistics.median(r["granwall_ns"] for r in results[lo]))
        e = (statistics.median(r["edmd_ns"] for r in results[hi])
             / statistics.median(r["edmd_ns"] for r in results[lo]))
        print(f"cost per collision from N = {lo} to {hi}: granwall x{g:.2f}, EDMD x{e:.2f}")
        if args.interleave:
            per_round = [(b["granwall_ns"] / a["granwall_ns"], b["edmd_ns"] / a["edmd_ns"])
                         for a, b in zip(results[lo], results[hi])]
            gr = [x[0] for x in per_round]
            er = [x[1] for x in per_round]
            print(f"  round by round: granwall x{statistics.median(gr):.2f} "
                  f"({min(gr):.2f}-{max(gr):.2f}), EDMD x{statistics.median(er):.2f} "
                  f"({min(er):.2f}-{max(er):.2f}); rounds: "
                  + ", ".join(f"{a:.2f}/{b:.2f}" for a, b in per_round))
    return 0


if __name__ == "__main__":
    sys.exit(main())
