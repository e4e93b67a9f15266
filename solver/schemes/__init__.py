"""SPH schemes behind one seam (``base``): a scene names its scheme with a settings object
(``scene.scheme``), and ``Simulation`` runs whatever ``settings.create(sim)`` returns.

    from solver import scenes
    from solver.schemes import WCSPH
    sc = scenes.dam_break(scheme=WCSPH(alpha=0.05))          # or scheme={"alpha": 0.05}

A new scheme is one module here (its settings dataclass, its ``TimeStep`` and its passes) and
one line in ``SCHEMES`` (docs/design.md, "Extending: a new scheme").
"""
from dataclasses import fields

from ..checks import check_keys
from .base import SchemeSettings, TimeStep
from .iisph import IISPH
from .wcsph import WCSPH

# name -> settings class; a dict spec picks one with its "name" key (default "wcsph")
SCHEMES = {"wcsph": WCSPH, "iisph": IISPH}


def scheme_from(spec, **defaults):
    """Scheme settings from a spec: None (the scene's ``defaults`` on the WCSPH scheme), a
    ``SchemeSettings`` (used as is), or a dict of settings overriding the defaults, with an
    optional ``"name"`` key naming the scheme in ``SCHEMES``. Unknown settings raise a
    ValueError naming them."""
    if isinstance(spec, SchemeSettings):
        return spec
    if spec is None:
        spec = {}
    if not isinstance(spec, dict):
        raise ValueError(f"scheme must be a scheme setting (e.g. WCSPH()), a dict or None, got "
                         f"{type(spec).__name__}")
    spec = dict(spec)
    name = spec.pop("name", "wcsph")
    if name not in SCHEMES:
        raise ValueError(f"scheme name must be one of {sorted(SCHEMES)}, got {name!r}")
    cls = SCHEMES[name]
    allowed = [f.name for f in fields(cls)]
    check_keys(f"scheme {name!r}", spec, allowed)
    merged = {k: v for k, v in defaults.items() if k in allowed}
    merged.update(spec)
    settings = cls(**merged)
    settings.validate()
    return settings


__all__ = ["IISPH", "SCHEMES", "SchemeSettings", "TimeStep", "WCSPH", "scheme_from"]
