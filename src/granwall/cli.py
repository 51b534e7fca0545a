"""The command line: a thin layer over the API (``granwall --help``)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .config import ConfigError

RESULT_ROWS = [
    ("r", "normalized slip g0/sqrt(3T), Eq. (14)"),
    ("S_over_N", "dynamic friction S/N"),
    ("Q_over_N_sqrt3T", "normalized energy flux, Eq. (17)"),
    ("N", "normal stress [m T0/sigma^3]"),
    ("S", "shear stress [m T0/sigma^3]"),
    ("D", "dissipation [m T0^1.5/sigma^3]"),
    ("T", "translational temperature at the wall [T0]"),
    ("tau", "rotational temperature at the wall [T0]"),
    ("sliding_fraction", "fraction of wall impacts that slide"),
    ("impact_rate", "wall impacts per unit area and time"),
]


#: share of sphere collisions the TC guard may touch before a run's results are flagged (the
#: e^p = 0.2 points of Fig. 5 reach 1.5-13 %, and their r moves with run.tc)
TC_TRUSTED = 0.01


def _fmt(v: float) -> str:
    return f"{v:.5g}" if isinstance(v, (int, float)) else str(v)


def results_table(summary: dict) -> str:
    """A short text table of the main wall statistics with their standard errors."""
    lines = [f"{'quantity':<18}{'value':>12}  {'std. error':>11}  meaning"]
    for key, meaning in RESULT_ROWS:
        lines.append(f"{key:<18}{_fmt(summary[key]):>12}  {_fmt(summary[key + '_err']):>11}  "
                     f"{meaning}")
    lines.append(f"{summary['n_particles']} spheres, {summary['n_hemispheres']} hemispheres, "
                 f"{summary['collisions']:,} collisions in {summary['elapsed_s']:.1f} s "
                 f"({summary['collisions_per_s']:.3g} collisions/s)")
    tc = summary.get("tc_fraction", 0.0) or 0.0
    if tc > TC_TRUSTED:
        lines.append(f"WARNING: the TC guard made {tc:.1%} of the sphere collisions elastic "
                     f"(more than {TC_TRUSTED:.0%}): the flow is collapsing onto the wall and "
                     "these numbers depend on run.tc; do not trust them")
    return "\n".join(lines)


def cmd_run(args) -> int:
    from . import config
    from .protocol import CaseRun

    if args.resume:
        run = CaseRun.resume(args.resume)
        out = Path(args.resume)
    else:
        cfg = config.load(args.config, args.set, seed=args.seed)
        out = Path(args.out)
        run = CaseRun(cfg, out=out)
    summary = run.run(progress_bar=not args.quiet)
    print(results_table(summary))
    print(f"results in {out}/")
    return 0


def cmd_theory(args) -> int:
    from .theory.table import run_theory
    return run_theory(args) or 0


def cmd_series(args) -> int:
    from . import config
    from .series import parse_values, run_series

    if (args.shear is None) == (args.gravity is None):
        raise ConfigError("series: give exactly one of --shear or --gravity")
    variable, text = ("flow.shear", args.shear) if args.shear is not None else \
        ("flow.gravity", args.gravity)
    values = parse_values(text)
    if args.down:
        values = values[::-1]
    cfg = config.load(args.config, args.set, seed=args.seed)
    df = run_series(cfg, variable, values, args.out, progress_bar=not args.quiet)
    cols = [variable] + [c for c in ("r", "S_over_N", "Q_over_N_sqrt3T") if c in df.columns]
    print(df[cols].to_string(index=False))
    print(f"results in {args.out}/ (series.csv, series.nc, one folder per point)")
    return 0


def cmd_sweep(args) -> int:
    from . import sweep

    if args.status:
        print(sweep.status_text(args.status, tracebacks=args.tracebacks))
        return 0
    if not args.matrix:
        raise ConfigError("sweep: give a MATRIX.toml (or --status DIR)")
    matrix = sweep.load_matrix(args.matrix)
    out = Path(args.out) if args.out else Path("runs") / Path(args.matrix).stem
    try:
        rep = sweep.run_sweep(matrix, out, scheduler=args.scheduler, workers=args.workers,
                              retries=args.retries, serial=args.serial,
                              point_timeout=args.point_timeout, progress_bar=not args.quiet)
    except KeyboardInterrupt:
        print(f"interrupted: what finished is kept in {out}/; run the same command again to "
              "continue", file=sys.stderr)
        return 130
    print(f"{rep.n_points} points: {rep.skipped} already done, {rep.completed} run now, "
          f"{len(rep.failed)} failed, {len(rep.blocked)} not run (an earlier point of their "
          f"series failed), {rep.seconds:.1f} s")
    for index, err in rep.failed:
        print(f"  point {index} failed: {err}", file=sys.stderr)
    print(f"results in {out}/results.parquet and results.csv")
    return 0 if rep.ok else 1


def cmd_refit(args) -> int:
    from .refit import main as refit_main
    return refit_main(args.table, plot_path=args.plot, r_split=args.r_split,
                      unweighted=args.unweighted)


def cmd_show(args) -> int:
    from .show import show
    return show(args.dir, plot=args.plot, plot_dir=args.plot_dir)


def cmd_figure(args) -> int:
    from .figures import make
    res, paths = make(args.number, args.results, quick=args.quick, overrides=args.set,
                      workers=args.workers, out_dir=args.out, progress_bar=not args.quiet)
    print(f"Fig. {args.number}: {res.n_cases} cases, {len(res.rows)} points -> "
          + ", ".join(str(p) for p in paths))
    return 0


def cmd_report(args) -> int:
    from .report import build
    page = build(args.results, args.out, numbers=args.figures, quick=args.quick or None,
                 run=not args.no_run, workers=args.workers)
    print(f"report: {page} (open it in a browser)")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="granwall",
        description="Rapid granular flows of frictional spheres against a flat, frictional wall "
                    "(Louge 1994): simulations and boundary-condition theory.")
    sub = parser.add_subparsers(dest="command", required=True)
    # temporary hook (continuum helper) until commands.ALL assembles the subcommands
    from .commands import bc as _bc_cmd, continuum as _continuum_cmd
    _bc_cmd.add_parser(sub), _continuum_cmd.add_parser(sub)

    p = sub.add_parser("run", help="run one steady point of the Couette cell")
    p.add_argument("config", nargs="?", help="TOML config (default: the built-in Fig. 2 case)")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a config field, e.g. --set wall.mu=0.2 (repeatable)")
    p.add_argument("--out", default="runs/default", help="result folder (default runs/default)")
    p.add_argument("--seed", type=int, help="override run.seed")
    p.add_argument("--resume", metavar="DIR", help="continue the run checkpointed in DIR")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_run)

    from .theory.table import add_theory_arguments
    p = sub.add_parser("theory", help="table of Jenkins' limits and the paper's fits vs r")
    add_theory_arguments(p)
    p.set_defaults(func=cmd_theory)

    p = sub.add_parser("series", help="a series of steady points at increasing (or decreasing) "
                                      "U/sqrt(T0) or gravity, each starting from the last (II.D)")
    p.add_argument("config", nargs="?", help="TOML config (default: the built-in Fig. 2 case)")
    p.add_argument("--shear", metavar="VALUES",
                   help="U/sqrt(T0) values: start:stop:count (e.g. 0.2:4.0:12) or a list 0.2,0.5,1")
    p.add_argument("--gravity", metavar="VALUES",
                   help="gravity phi sigma/T0 values at the config's shear (Fig. 5)")
    p.add_argument("--down", action="store_true", help="run the values in decreasing order")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a config field (repeatable)")
    p.add_argument("--seed", type=int, help="override run.seed")
    p.add_argument("--out", default="runs/series", help="result folder (default runs/series)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_series)

    p = sub.add_parser("sweep", help="a parameter matrix on dask.distributed (resumable)")
    p.add_argument("matrix", nargs="?", help="matrix TOML ([base], [axes]; see granwall.sweep)")
    p.add_argument("--out", help="sweep folder (default runs/<matrix name>)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running dask scheduler, e.g. tcp://host:8786 (default: a local "
                        "cluster, one single-threaded worker per core)")
    p.add_argument("--workers", type=int, help="workers of the local cluster (default: cores)")
    p.add_argument("--retries", type=int, default=2, help="retries of a point that fails")
    p.add_argument("--serial", action="store_true", help="run in this process, without dask")
    p.add_argument("--point-timeout", type=float, metavar="S",
                   help="fail a point still running after S seconds (ends its worker process)")
    p.add_argument("--status", metavar="DIR", help="report done / running / failed points of DIR")
    p.add_argument("--tracebacks", action="store_true", help="with --status: full tracebacks")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("refit", help="refit the constants of Eqs. (25)-(29) to a results table")
    p.add_argument("table", help="results.parquet / results.csv (columns r, S_over_N, "
                                 "Q_over_N_sqrt3T, wall.e, wall.mu, wall.beta0, ...)")
    p.add_argument("--plot", metavar="PNG", help="figure (default TABLE_refit.png beside it)")
    p.add_argument("--r-split", type=float, help="r above which Eq. (29) is fitted (default: "
                                                 "Jenkins' all-sliding condition)")
    p.add_argument("--unweighted", action="store_true", help="ignore the _err columns")
    p.set_defaults(func=cmd_refit)

    p = sub.add_parser("show", help="print a run's summary; --plot saves its profiles and "
                                    "histograms as PNG")
    p.add_argument("dir", help="a run folder (summary.json, profiles.nc, histograms.nc)")
    p.add_argument("--plot", action="store_true",
                   help="save profiles.png and histograms.png (Figs. 22, 23, 25, 26, 31)")
    p.add_argument("--plot-dir", metavar="DIR", help="folder of the PNGs (default: the run's)")
    p.set_defaults(func=cmd_show)

    p = sub.add_parser("figure", help="run a figure's campaign if needed, draw it (PNG + SVG)")
    p.add_argument("number", type=int, choices=range(1, 34), metavar="NN",
                   help="figure of the paper, 1..33")
    p.add_argument("--results", default="runs/figures",
                   help="folder of the campaigns' results (default runs/figures)")
    p.add_argument("--quick", action="store_true",
                   help="preview: short runs, three values per series (results in NAME.quick)")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a field of every campaign's base config (repeatable)")
    p.add_argument("--workers", type=int, help="sweep workers (default: cores; --quick: serial)")
    p.add_argument("--out", help="folder of the images (default RESULTS/figures)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_figure)

    p = sub.add_parser("report", help="one static HTML page with every figure, its numbers and "
                                      "the run metadata")
    p.add_argument("--results", default="runs/figures", help="campaign results (runs/figures)")
    p.add_argument("--out", default="report", help="folder of index.html (default report/)")
    p.add_argument("--quick", action="store_true", help="use (and run) the quick previews")
    p.add_argument("--no-run", action="store_true",
                   help="draw only what is saved; do not run missing campaigns")
    p.add_argument("--figures", type=int, nargs="+", metavar="NN", help="only these figures")
    p.add_argument("--workers", type=int, help="sweep workers (default: cores)")
    p.set_defaults(func=cmd_report)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ConfigError as err:
        print(f"granwall: {err}", file=sys.stderr)
        return 2
    except FileNotFoundError as err:
        print(f"granwall: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
