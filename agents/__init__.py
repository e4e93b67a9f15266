"""Training and evaluation scripts (Stable-Baselines3) and scripted baselines for sph-gym.

The environments are reached only through ``gym.make``. ``agents.baselines`` needs nothing
beyond the environments; ``agents.train`` and ``agents.evaluate`` need the ``train`` extra:
``pip install -e ".[train]"``.
"""


def require_sb3():
    """Import stable_baselines3, or exit with the install hint."""
    try:
        import stable_baselines3  # noqa: F401
        import torch  # noqa: F401
    except ImportError as e:
        raise SystemExit("this script needs Stable-Baselines3 and PyTorch, the optional 'train' "
                         "extra: pip install -e \".[train]\" (CPU torch: pip install torch==2.13.0 "
                         f"first). Missing: {e.name}") from None
