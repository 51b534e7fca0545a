"""``granwall theory``: Jenkins' limits and the paper's fits against r, for one wall."""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

NAME = "theory"
#: random close packing: the fluid theories behind Eqs. (34)-(39) (Percus-Yevick, HAB) have no
#: meaning beyond it, although crystals reach pi/sqrt(18) = 0.74
NU_MAX = 0.64
#: most slips a table may have
R_COUNT_MAX = 100_000


def _bounded(name: str, low: float, high: float, inf_ok: bool = False):
    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
        if math.isnan(v) or (math.isinf(v) and not (inf_ok and v > 0)):
            raise argparse.ArgumentTypeError(
                f"{text!r} is not finite ({name}{', or inf' if inf_ok else ''})")
        if not low <= v <= high:
            raise argparse.ArgumentTypeError(f"{v:g} is out of range ({name})")
        return v
    return parse


def _nu(text: str) -> float:
    v = _bounded(f"volume fraction, 0 < nu < {NU_MAX}", -math.inf, math.inf)(text)
    if v <= 0.0 or v >= NU_MAX:
        raise argparse.ArgumentTypeError(
            f"{v:g} is out of range (volume fraction, 0 < nu < {NU_MAX}, random close packing)")
    return v


def parse_r(text: str) -> np.ndarray:
    """``start:stop:count`` (linspace), ``start:stop`` (12 points), ``a,b,c`` or one number;
    every slip finite and >= 0, at most :data:`R_COUNT_MAX` of them."""
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) not in (2, 3):
                raise ValueError
            count = int(parts[2]) if len(parts) == 3 else 12
            if not 1 <= count <= R_COUNT_MAX:
                raise ValueError
            r = np.linspace(float(parts[0]), float(parts[1]), count)
        else:
            r = np.array([float(x) for x in text.split(",") if x.strip()])
        if r.size == 0:
            raise ValueError
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not START:STOP[:COUNT], a comma list or a number (COUNT 1 .. "
            f"{R_COUNT_MAX})") from None
    if not np.all(np.isfinite(r)) or np.any(r < 0):
        raise argparse.ArgumentTypeError(f"{text!r}: every slip must be finite and >= 0")
    return r


def add_arguments(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    add = parser.add_argument
    add("--e", type=_bounded("normal restitution, 0 <= e <= 1", 0.0, 1.0), default=0.9,
        help="normal restitution of the wall, 0 .. 1 (default 0.9)")
    add("--mu", type=_bounded("friction, mu >= 0", 0.0, math.inf, inf_ok=True), default=0.3,
        help="wall friction, >= 0, 'inf' allowed (default 0.3)")
    add("--beta0", type=_bounded("tangential restitution, -1 <= beta0 <= 1", -1.0, 1.0), default=0.0,
        help="tangential restitution of the wall, -1 .. 1 (default 0)")
    add("--nu", type=_nu, default=None,
        help=f"bulk volume fraction near the wall, 0 < nu < {NU_MAX} (adds Eqs. 35, 38, 39)")
    add("--r", type=parse_r, default=parse_r("0.1:3:12"),
        help="normalized slips: START:STOP[:COUNT], a comma list or a number (default 0.1:3:12)")
    add("--json", action="store_true", help="print the rows as JSON (inf and NaN as null)")
    return parser


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(NAME, help="table of Jenkins' limits and the paper's fits vs r",
                              description="Closed-form predictions for a flat frictional wall "
                                          "(Louge 1994, Eqs. 19-46).")
    add_arguments(p)


def main(args, out=None) -> int:
    from ..theory.table import format_prediction_table, json_rows, prediction_table
    out = sys.stdout if out is None else out
    rows = prediction_table(args.e, args.mu, args.beta0, args.r, nu=args.nu)
    if args.json:
        print(json.dumps(json_rows(rows), indent=2, allow_nan=False), file=out)
    else:
        print(format_prediction_table(rows), file=out)
    return 0


def main_theory(argv=None) -> int:
    """``granwall theory`` with its own parser (for scripts): parse ``argv``, print, return;
    bad options exit with status 2 and one line, as on the command line."""
    from ._common import ArgumentParser
    parser = add_arguments(ArgumentParser(prog="granwall theory"))
    return main(parser.parse_args(argv))
