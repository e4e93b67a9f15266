"""Argument checks shared by the solver, the environments and the agents: each raises a
``ValueError`` that names the parameter, the allowed range and the value it got, before
anything is allocated or compiled."""
import math


def check_range(name, value, lo=None, hi=None, lo_open=False, hi_open=False):
    """``value`` must be a finite real number in [lo, hi] (open ends with ``lo_open`` /
    ``hi_open``); bools are refused."""
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if ok and lo is not None:
        ok = value > lo if lo_open else value >= lo
    if ok and hi is not None:
        ok = value < hi if hi_open else value <= hi
    if not ok:
        lo_s = "" if lo is None else (f"> {lo}" if lo_open else f">= {lo}")
        hi_s = "" if hi is None else (f"< {hi}" if hi_open else f"<= {hi}")
        rng = " and ".join(s for s in (lo_s, hi_s) if s)
        raise ValueError(f"{name} must be a finite number {rng}, got {value!r}")


def check_int(name, value, lo=None, hi=None):
    """``value`` must be an int (not a bool) in [lo, hi]."""
    ok = isinstance(value, int) and not isinstance(value, bool)
    ok = ok and (lo is None or value >= lo) and (hi is None or value <= hi)
    if not ok:
        rng = " and ".join(s for s in ((f">= {lo}" if lo is not None else ""),
                                       (f"<= {hi}" if hi is not None else "")) if s)
        raise ValueError(f"{name} must be an integer {rng}, got {value!r}")


def check_dim(dim):
    """The solver's dimensions: 2 (a vertical x-z slice of unit span) or 3."""
    if dim not in (2, 3) or isinstance(dim, bool):
        raise ValueError(f"dim must be 2 or 3, got {dim!r}")


def check_choice(name, value, choices):
    """``value`` must be one of ``choices`` (any iterable of names)."""
    choices = tuple(choices)
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, sorted(choices)))}, "
                         f"got {value!r}")


def check_vec(name, value, dim):
    """A sequence of ``dim`` finite numbers, returned as a tuple of floats."""
    try:
        t = tuple(float(c) for c in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a sequence of {dim} numbers, got {value!r}") from None
    if len(t) != dim or not all(math.isfinite(c) for c in t):
        raise ValueError(f"{name} must be {dim} finite numbers, got {value!r}")
    return t


def check_keys(name, given, allowed):
    """Every key of the mapping ``given`` must be in ``allowed`` (nothing silently ignored)."""
    unknown = sorted(set(given) - set(allowed))
    if unknown:
        raise ValueError(f"{name} has no setting {', '.join(map(repr, unknown))}; it takes "
                         f"{', '.join(sorted(allowed))}")
