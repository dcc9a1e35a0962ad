"""windtrain: what turbulent wind does to a wind turbine's herringbone planetary gearbox.

Rust core, numpy in and out. SI units everywhere (m, s, rad, N, N m) unless a name says otherwise.

Configuration classes (``Scenario``, ...) hold the paper's defaults; construct them with keyword
arguments (``Scenario(simulation={"seed": 3})``), from a dict (``from_dict``) or a TOML file
(``from_toml``), and turn them back into a dict (``to_dict``) or TOML (``to_toml``). Every object
pickles, so a Dask or Ray user can map a scenario over a cluster.

Long calls release the GIL, take ``n_threads=`` (a rayon pool for that call; default: the
environment's ``RAYON_NUM_THREADS`` or ``OMP_NUM_THREADS``, else every core), show a tqdm bar with
``progress=True`` and stop on Ctrl-C (``KeyboardInterrupt``).

Errors: ``ConfigError`` (a ``ValueError``; ``.field`` names the dotted field path) for bad input,
``SimulationError`` for a run that failed (e.g. went unstable), ``CancelledError`` for a cancelled
call; all but ``ConfigError`` derive from ``WindtrainError``.
"""

from windtrain._windtrain import (
    CancelledError,
    ConfigError,
    Scenario,
    SimulationError,
    WindtrainError,
    __version__,
    default_scenario,
)

__all__ = [
    "__version__",
    "default_scenario",
    "Scenario",
    "WindtrainError",
    "ConfigError",
    "SimulationError",
    "CancelledError",
]
