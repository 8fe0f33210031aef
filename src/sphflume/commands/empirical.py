"""`sphflume empirical`: Goda (1974) or Goda-Takahashi (1994) wave pressures and forces on a wall.

Prints one JSON object (SI units: m, Pa, N/m, N·m/m) with keys L, eta_star, alpha1, alpha2, alpha3,
alpha_I (takahashi only), p1, p2, p3, p4, pu, horizontal_force, horizontal_moment, uplift_force,
uplift_moment (the last two null when --B is not given). Formulas: sphflume.analysis.empirical.
"""
from __future__ import annotations

import json
import math
import sys

#: option -> (attribute, what is allowed, test)
_LIMITS = {
    "--H": ("H", "a wave height > 0 m", lambda v: v > 0),
    "--T": ("T", "a period > 0 s", lambda v: v > 0),
    "--h": ("h", "a depth > 0 m", lambda v: v > 0),
    "--d": ("d", "a depth > 0 m, not more than --h", lambda v: v > 0),
    "--h-prime": ("h_prime", "a depth >= 0 m", lambda v: v >= 0),
    "--hc": ("hc", "a crest height >= 0 m above still water", lambda v: v >= 0),
    "--BM": ("BM", "a berm width >= 0 m", lambda v: v >= 0),
    "--hb": ("hb", "a depth > 0 m", lambda v: v > 0),
    "--beta": ("beta", "an angle strictly between -90 and 90 degrees", lambda v: -90 < v < 90),
    "--rho": ("rho", "a density > 0 kg/m^3", lambda v: v > 0),
    "--g": ("g", "a gravity > 0 m/s^2", lambda v: v > 0),
    "--B": ("B", "a base width >= 0 m", lambda v: v >= 0),
}


def register(sub) -> None:
    p = sub.add_parser(
        "empirical",
        help="Goda (1974) / Goda-Takahashi (1994) pressures and forces on a vertical wall",
        description="Goda (1974) or Goda with the impulsive coefficient of Takahashi et al. (1994). "
        "SI units. Pressures exclude the still-water hydrostatic part.",
    )
    p.add_argument("--method", choices=("goda", "takahashi"), required=True)
    p.add_argument("--H", type=float, required=True, help="design wave height (m)")
    p.add_argument("--T", type=float, required=True, help="wave period (s)")
    p.add_argument("--h", type=float, required=True, help="water depth at the site (m)")
    p.add_argument("--d", type=float, required=True, help="depth above the berm / armour (m)")
    p.add_argument("--h-prime", dest="h_prime", type=float, required=True,
                   help="depth of the wall base below still water (m)")
    p.add_argument("--hc", type=float, required=True, help="wall crest above still water (m)")
    p.add_argument("--BM", type=float, default=None,
                   help="berm width (m); required for --method takahashi")
    p.add_argument("--hb", type=float, default=None,
                   help="depth where breaking is evaluated (m); default --h")
    p.add_argument("--beta", type=float, default=0.0,
                   help="wave angle to the wall normal, degrees, used as given (default 0)")
    p.add_argument("--rho", type=float, default=None, help="water density (kg/m^3), default 1000")
    p.add_argument("--g", type=float, default=None, help="gravity (m/s^2), default 9.81")
    p.add_argument("--B", type=float, default=None,
                   help="base width for uplift (m); without it uplift force/moment are null")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object (the only output format; accepted for clarity)")
    p.set_defaults(func=run, _parser=p)


def _validate(args) -> str | None:
    for option, (attr, allowed, ok) in _LIMITS.items():
        value = getattr(args, attr)
        if value is None:
            continue
        if not math.isfinite(value) or not ok(value):
            return f"{option} must be {allowed}; got {value!r}"
    if args.d > args.h:
        return f"--d must be {_LIMITS['--d'][1]}; got --d {args.d!r} with --h {args.h!r}"
    if args.method == "takahashi" and args.BM is None:
        return "--BM (berm width, >= 0 m) is required with --method takahashi"
    return None


def run(args) -> int:
    from sphflume.analysis import empirical

    problem = _validate(args)
    if problem:
        args._parser.error(problem)  # prints usage + message, exits 2
    common = dict(H=args.H, T=args.T, h=args.h, d=args.d, h_prime=args.h_prime, hc=args.hc,
                  hb=args.hb, beta=args.beta,
                  rho=empirical.DEFAULT_RHO if args.rho is None else args.rho,
                  g=empirical.DEFAULT_G if args.g is None else args.g, B=args.B)
    try:
        if args.method == "goda":
            result = empirical.goda(**common)
        else:
            result = empirical.takahashi(B_M=args.BM, **common)
    except ValueError as exc:  # anything the option checks above did not catch
        print(f"sphflume empirical: error: {exc}", file=sys.stderr)
        return 2
    out = result.to_dict()
    if args.method == "goda":
        out.pop("alpha_I")
    print(json.dumps(out))
    return 0
