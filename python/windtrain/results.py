"""Result classes of the study: rotor loads, gear dynamics, a whole run, a sweep.

Plain Python classes holding numpy arrays (moved out of Rust without a copy), so they pickle with
protocol-5 buffers and travel through Dask or Ray unchanged. ``to_dataframe()`` and ``to_xarray()``
import pandas and xarray only when called. SI units; the unit is in every name.

Array layouts:

- time series: ``(nt,)``;
- per blade: ``(n_blades, nt)``;
- per side and planet: ``(2, n_planets, nt)`` with side 0 = left helix half, 1 = right.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:  # pragma: no cover - typing only
    import pandas as pd
    import xarray as xr

    from windtrain._windtrain import Scenario

Array = npt.NDArray[np.float64]

SIDES = ("left", "right")


def _split(cls: type, d: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """Known fields of a dataclass and the rest (fields the Rust side added since)."""
    names = {f.name for f in fields(cls)} - {"extra"}
    return {k: v for k, v in d.items() if k in names}, {k: v for k, v in d.items() if k not in names}


def _import(name: str, extra: str) -> Any:
    try:
        return __import__(name)
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(f"this needs {name}: pip install {name} (or windtrain[{extra}])") from e


@dataclass(frozen=True, eq=False)
class AeroSeries:
    """Rotor loads in time (the gearbox's input)."""

    time_s: Array
    """Sample times, s."""
    azimuth_rad: Array
    """Azimuth of blade 1, rad (0 = pointing up)."""
    hub_torque_n_m: Array
    """Aerodynamic torque about the rotor axis, N m."""
    blade_torque_n_m: Array
    """Torque of each blade, (n_blades, nt), N m."""
    thrust_n: Array
    """Rotor thrust, N."""
    power_w: Array
    """Aerodynamic power, W."""
    hub_mean_speed_m_s: float
    """Mean wind speed at hub height of the field, m/s."""
    extra: dict[str, Any] = field(default_factory=dict)
    """Outputs of newer Rust versions not listed above, by their Rust field name."""

    @classmethod
    def _from_native(cls, d: dict[str, Any]) -> AeroSeries:
        known, rest = _split(cls, d)
        return cls(**known, extra=rest)

    def __getitem__(self, key: str) -> Any:
        # Mapping access, so an AeroSeries can be handed back to the native gear stage.
        return getattr(self, key)

    def to_dataframe(self) -> pd.DataFrame:
        """Time-indexed table: azimuth (deg), hub and blade torques, thrust, power; units in
        ``df.attrs["units"]``."""
        pd = _import("pandas", "pandas")
        cols: dict[str, Array] = {
            "azimuth_deg": np.degrees(self.azimuth_rad),
            "hub_torque_n_m": self.hub_torque_n_m,
        }
        for b, v in enumerate(self.blade_torque_n_m):
            cols[f"blade{b + 1}_torque_n_m"] = v
        cols["thrust_n"] = self.thrust_n
        cols["power_w"] = self.power_w
        df = pd.DataFrame(cols, index=pd.Index(self.time_s, name="time_s"))
        df.attrs["units"] = {"time_s": "s", "azimuth_deg": "deg", "thrust_n": "N", "power_w": "W",
                             **{c: "N m" for c in cols if c.endswith("_n_m")}}
        return df

    def to_xarray(self) -> xr.Dataset:
        """Dataset with dims ``time`` and ``blade``; ``units`` attrs on every variable."""
        xr = _import("xarray", "xarray")
        t = xr.IndexVariable("time", self.time_s, attrs={"units": "s"})
        blades = np.arange(1, self.blade_torque_n_m.shape[0] + 1)
        return xr.Dataset(
            {
                "azimuth": (("time",), self.azimuth_rad, {"units": "rad"}),
                "hub_torque": (("time",), self.hub_torque_n_m, {"units": "N m"}),
                "blade_torque": (("blade", "time"), self.blade_torque_n_m, {"units": "N m"}),
                "thrust": (("time",), self.thrust_n, {"units": "N"}),
                "power": (("time",), self.power_w, {"units": "W"}),
            },
            coords={"time": t, "blade": blades},
            attrs={"hub_mean_speed_m_s": self.hub_mean_speed_m_s},
        )


@dataclass(frozen=True, eq=False)
class GearSeries:
    """Gear dynamics in time: mesh forces, load sharing (eq. 39), displacements."""

    time_s: Array
    """Sample times, s."""
    sun_planet_force_n: Array
    """Sun-planet mesh forces, (2, n_planets, nt), N."""
    ring_planet_force_n: Array
    """Ring-planet mesh forces, (2, n_planets, nt), N."""
    sl_sun_planet: Array
    """Time-varying load-sharing coefficients sl_sp (eq. 39), (2, n_planets, nt)."""
    sl_ring_planet: Array
    """Time-varying load-sharing coefficients sl_rp (eq. 39), (2, n_planets, nt)."""
    displacements: dict[str, Array]
    """Displacements of the central members by channel name (e.g. ``ring_left_axial``), m."""
    displacement_units: dict[str, str]
    """Unit of each displacement channel."""
    step_s: float
    """RK4 step used, s."""
    extra: dict[str, Any] = field(default_factory=dict)
    """Outputs of newer Rust versions not listed above, by their Rust field name."""

    @classmethod
    def _from_native(cls, d: dict[str, Any]) -> GearSeries:
        known, rest = _split(cls, d)
        return cls(**known, extra=rest)

    @property
    def n_planets(self) -> int:
        """Number of planets."""
        return int(self.sun_planet_force_n.shape[1])

    def to_dataframe(self) -> pd.DataFrame:
        """Time-indexed table with columns like the CLI's CSV: ``Fsp1_L``, ``sl_rp2_R``, ...;
        units in ``df.attrs["units"]``."""
        pd = _import("pandas", "pandas")
        cols: dict[str, Array] = {}
        for name, a in (
            ("Fsp", self.sun_planet_force_n),
            ("Frp", self.ring_planet_force_n),
            ("sl_sp", self.sl_sun_planet),
            ("sl_rp", self.sl_ring_planet),
        ):
            for s, side in enumerate("LR"):
                for i in range(a.shape[1]):
                    cols[f"{name}{i + 1}_{side}"] = a[s, i]
        units = {c: ("N" if c.startswith("F") else "1") for c in cols}
        cols.update(self.displacements)
        units.update(self.displacement_units)
        df = pd.DataFrame(cols, index=pd.Index(self.time_s, name="time_s"))
        df.attrs["units"] = {"time_s": "s", **units}
        return df

    def to_xarray(self) -> xr.Dataset:
        """Dataset with dims ``side`` (left, right), ``planet`` (1..N), ``time``."""
        xr = _import("xarray", "xarray")
        dims = ("side", "planet", "time")
        data: dict[str, Any] = {
            "sun_planet_force": (dims, self.sun_planet_force_n, {"units": "N"}),
            "ring_planet_force": (dims, self.ring_planet_force_n, {"units": "N"}),
            "sl_sun_planet": (dims, self.sl_sun_planet, {"units": "1", "description": "eq. 39"}),
            "sl_ring_planet": (dims, self.sl_ring_planet, {"units": "1", "description": "eq. 39"}),
        }
        for k, v in self.displacements.items():
            data[k] = (("time",), v, {"units": self.displacement_units.get(k, "m")})
        return xr.Dataset(
            data,
            coords={
                "time": xr.IndexVariable("time", self.time_s, attrs={"units": "s"}),
                "side": list(SIDES),
                "planet": np.arange(1, self.n_planets + 1),
            },
            attrs={"step_s": self.step_s},
        )


@dataclass(frozen=True, eq=False)
class RunResult:
    """Everything one run produced, with the scenario that produced it."""

    scenario: Scenario
    """The scenario (after defaults and overrides)."""
    aero: AeroSeries
    """Rotor loads."""
    gear: GearSeries
    """Gear dynamics."""
    load_sharing: dict[str, dict[str, float]]
    """Eq. 40 global coefficients with window statistics: keys ``sp_left``, ``sp_right``,
    ``rp_left``, ``rp_right``, each a dict with ``global_sl``, ``amplitude``, ``peak_to_peak``, ..."""
    timing_s: dict[str, float] = field(default_factory=dict)
    """Wall time per stage (``wind_s``, ``aero_s``, ``gear_s``), s."""

    @classmethod
    def _from_native(cls, d: dict[str, Any]) -> RunResult:
        return cls(
            scenario=d["scenario"],
            aero=AeroSeries._from_native(d["aero"]),
            gear=GearSeries._from_native(d["gear"]),
            load_sharing=d["load_sharing"],
            timing_s=d["timing_s"],
        )

    def global_sl(self) -> dict[str, float]:
        """Eq. 40's four global coefficients ``{"sp_left": SL, ...}``."""
        return {k: v["global_sl"] for k, v in self.load_sharing.items()}

    def __repr__(self) -> str:
        sl = ", ".join(f"{k}={v:.4f}" for k, v in self.global_sl().items())
        return f"RunResult({self.scenario!r}, nt={self.gear.time_s.size}, SL: {sl})"


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Global load sharing of every case of a sweep, case index first (Cartesian product, first
    axis slowest)."""

    parameters: list[str]
    """Swept dotted parameter paths, in axis order."""
    axes: dict[str, Array]
    """Values of each axis."""
    cases: list[list[tuple[str, float]]]
    """The (parameter, value) pairs of each case."""
    load_sharing: list[dict[str, dict[str, float]]]
    """Per case: the same dict as ``RunResult.load_sharing``."""

    @classmethod
    def _from_native(cls, d: dict[str, Any]) -> SweepResult:
        return cls(
            parameters=list(d["parameters"]),
            axes=dict(d["axes"]),
            cases=[[tuple(p) for p in c] for c in d["cases"]],
            load_sharing=list(d["load_sharing"]),
        )

    @property
    def shape(self) -> tuple[int, ...]:
        """Grid shape, one length per axis."""
        return tuple(self.axes[p].size for p in self.parameters)

    def grid(self, key: str = "rp_left", stat: str = "global_sl") -> Array:
        """One statistic on the sweep grid, shape :attr:`shape` (e.g. Fig. 12a: ``"rp_left"``)."""
        v = np.array([c[key][stat] for c in self.load_sharing], dtype=np.float64)
        return v.reshape(self.shape)

    def to_dataframe(self) -> pd.DataFrame:
        """One row per case: the swept values and every global coefficient and statistic."""
        pd = _import("pandas", "pandas")
        rows = []
        for case, ls in zip(self.cases, self.load_sharing, strict=True):
            row: dict[str, float] = dict(case)
            for key, stats in ls.items():
                for stat, v in stats.items():
                    row[f"{key}.{stat}"] = v
            rows.append(row)
        return pd.DataFrame(rows)

    def to_xarray(self) -> xr.Dataset:
        """Dataset of the global coefficients over the sweep axes (dims = parameter paths)."""
        xr = _import("xarray", "xarray")
        keys = list(self.load_sharing[0]) if self.load_sharing else []
        data = {
            f"SL_{k}": (tuple(self.parameters), self.grid(k), {"units": "1", "description": "eq. 40"})
            for k in keys
        }
        return xr.Dataset(data, coords={p: self.axes[p] for p in self.parameters})
