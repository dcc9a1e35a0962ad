"""windtrain: what turbulent wind does to a wind turbine's herringbone planetary gearbox.

Rust core, numpy in and out. SI units everywhere (m, s, rad, N, N m) unless a name says otherwise.
"""

from windtrain._windtrain import (
    CancelledError,
    ConfigError,
    SimulationError,
    WindtrainError,
    __version__,
    default_scenario,
)

__all__ = [
    "__version__",
    "default_scenario",
    "WindtrainError",
    "ConfigError",
    "SimulationError",
    "CancelledError",
]
