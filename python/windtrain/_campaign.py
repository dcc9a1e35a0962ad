"""Design-load campaigns (IEC 61400-1 DLC 1.2): run, plan, run one case, collect.

The functions call the same Rust code as ``windtrain campaign``; see docs/campaign.md for the
campaign file. A campaign folder holds ``campaign.json`` (the resolved campaign and its hash),
``cases/<id>.json`` (one result per case), ``results/`` (CSV and JSON) and ``report.html``.

On a cluster, plan once, map ``run_case`` over the case files and collect::

    paths = windtrain.campaign_plan("campaign.toml", out="dlc12")
    futures = client.map(windtrain.run_case, paths, out="dlc12", n_threads=1)
    client.gather(futures)
    res = windtrain.collect("dlc12")

Every path gives the same results, bit for bit: each case is computed from its own case file,
and ``collect`` reads the case files in case order.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Union

from windtrain import _windtrain as _native

if TYPE_CHECKING:  # pragma: no cover - typing only
    import pandas as pd

PathLike = Union[str, "os.PathLike[str]"]

__all__ = ["CampaignResults", "campaign", "campaign_plan", "collect", "run_case"]


def _pd() -> Any:
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("campaign tables need pandas: pip install windtrain[pandas]") from e
    return pandas


class CampaignResults(Mapping[str, Any]):
    """The results of a campaign (``results/campaign_results.json`` as a mapping) with pandas
    tables; each table's ``attrs["units"]`` maps its columns to units."""

    def __init__(self, data: dict[str, Any]):
        self._data = data

    def __getitem__(self, key: str) -> Any:
        return self._data[key]

    def __iter__(self) -> Any:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __repr__(self) -> str:
        return (
            f"CampaignResults(hash={self._data['campaign_hash']!r}, "
            f"cases={len(self._data['cases'])}, bins={len(self._data['schedules'])})"
        )

    @property
    def incomplete(self) -> dict[str, Any] | None:
        """``None`` for a complete campaign; collected with ``allow_incomplete=True`` over a
        folder with missing or failed cases: ``{"missing": [ids], "failed": [(id, message)],
        "hours_left_out": h}`` (each bin's hours are shared by its finished seeds)."""
        inc = self._data.get("incomplete")
        return None if inc is None else dict(inc)

    @property
    def failed(self) -> list[tuple[str, str]]:
        """The failed cases as ``(id, message)`` (empty for a complete campaign)."""
        inc = self._data.get("incomplete")
        return [] if inc is None else [(str(i), str(m)) for i, m in inc["failed"]]

    @property
    def campaign_hash(self) -> str:
        """Hash of the resolved campaign (16 hex digits)."""
        return str(self._data["campaign_hash"])

    def bins(self) -> pd.DataFrame:
        """One row per wind-speed bin: edges, centre, probability, lifetime hours, sigma_1."""
        df = _pd().DataFrame(self._data["bins"]["bins"])
        df.attrs["units"] = {
            "lower_m_s": "m/s",
            "upper_m_s": "m/s",
            "centre_m_s": "m/s",
            "probability": "-",
            "hours": "h",
            "sigma_ntm_m_s": "m/s",
        }
        return df

    def schedules(self) -> pd.DataFrame:
        """Power curve, pitch and speed schedules: one row per bin, ``<channel>_mean`` columns
        (mean over the bin's cases of the case means) and ``<channel>_std`` (over the seeds)."""
        rows = []
        units: dict[str, str] = {"wind_speed_m_s": "m/s", "hours": "h", "cases": "-"}
        for s in self._data["schedules"]:
            row: dict[str, Any] = {
                "bin": s["bin"],
                "wind_speed_m_s": s["wind_speed_m_s"],
                "cases": s["cases"],
                "hours": s["hours"],
            }
            for name, unit, mean, std in s["channels"]:
                row[f"{name}_mean"] = mean
                row[f"{name}_std"] = std
                units[f"{name}_mean"] = unit
                units[f"{name}_std"] = unit
            rows.append(row)
        df = _pd().DataFrame(rows).set_index("bin")
        df.attrs["units"] = units
        return df

    def lifetime_del(self) -> pd.DataFrame:
        """Lifetime DELs: one row per channel, one column per Wohler exponent (``del_m4``...)."""
        pd_ = _pd()
        long = pd_.DataFrame(self._data["lifetime_del"])
        wide = long.pivot(index="channel", columns="wohler_exponent", values="del")
        wide = wide.reindex(list(dict.fromkeys(long["channel"])))
        wide.columns = [f"del_m{m:g}" for m in wide.columns]
        units = dict(zip(long["channel"], long["unit"]))
        wide.attrs["units"] = units
        wide.attrs["n_eq"] = float(long["n_eq"].iloc[0]) if len(long) else float("nan")
        return wide

    def statistics(self) -> pd.DataFrame:
        """DLC 1.1-style statistics: one row per case and channel (min, mean, max, std)."""
        rows = []
        units: dict[str, str] = {}
        for c in self._data["cases"]:
            case = c["case"]
            for s in c["statistics"]:
                units[s["name"]] = s["unit"]
                rows.append(
                    {
                        "case": case["id"],
                        "bin": case["bin"],
                        "wind_speed_m_s": case["wind_speed_m_s"],
                        "seed": case["seed"],
                        "channel": s["name"],
                        "min": s["min"],
                        "mean": s["mean"],
                        "max": s["max"],
                        "std": s["std"],
                    }
                )
        df = _pd().DataFrame(rows)
        df.attrs["units"] = units
        return df

    def load_duration(self) -> pd.DataFrame:
        """Lifetime LDD of the carrier torque: one row per torque bin, time in s and h,
        revolutions, cumulative columns (at or above the bin's lower edge)."""
        df = _pd().DataFrame(self._data["ldd"]["bins"])
        df["time_h"] = df["time_s"] / 3600.0
        df["cumulative_time_h"] = df["cumulative_time_s"] / 3600.0
        df.attrs["units"] = {
            "lower_n_m": "N m",
            "upper_n_m": "N m",
            "level_n_m": "N m",
            "time_s": "s",
            "time_h": "h",
            "revolutions": "-",
            "cumulative_time_s": "s",
            "cumulative_time_h": "h",
            "cumulative_revolutions": "-",
        }
        df.attrs["equivalent_torque_n_m"] = dict(self._data["equivalent_torque"])
        return df

    def k_gamma(self, mesh: str = "sun_planet") -> pd.DataFrame:
        """K_gamma per carrier-torque bin for ``mesh`` (``"sun_planet"`` or ``"ring_planet"``)."""
        if mesh not in ("sun_planet", "ring_planet"):
            raise ValueError(f"mesh = {mesh!r}: allowed 'sun_planet' or 'ring_planet'")
        k = self._data[f"k_gamma_{mesh}"]
        df = _pd().DataFrame(
            [{key: v for key, v in b.items() if key != "planet_mean_load_n"} for b in k["bins"]]
        )
        # An empty bin has no K_gamma: NaN in a float column and NA in a nullable boolean one,
        # not None in object columns.
        for col in df.columns:
            if col.startswith("exceeds"):
                df[col] = df[col].astype("boolean")
            elif col.startswith("k_gamma"):
                df[col] = df[col].astype("float64")
        df.attrs["units"] = {"lower_n_m": "N m", "upper_n_m": "N m", "k_gamma_mean": "-"}
        df.attrs["standard_k_gamma"] = k["standard_k_gamma"]
        df.attrs["n_planets"] = k["n_planets"]
        return df


def campaign(
    config: PathLike | dict[str, Any],
    *,
    out: PathLike,
    overwrite: bool = False,
    allow_incomplete: bool = False,
    n_threads: int | None = None,
    progress: bool = False,
) -> CampaignResults:
    """Run a design-load campaign into ``out`` (cases in parallel, resumable) and collect it.

    ``config`` is a campaign file (TOML or JSON) or a dict of its fields. A folder of another
    campaign is refused (``ConfigError``) unless ``overwrite=True``. A case that fails is
    recorded (``out/cases/<id>.error.json``) and the others run; then ``SimulationError`` lists
    the failures, or with ``allow_incomplete=True`` the results cover the finished cases
    (``.failed``, ``.incomplete``). Calling again retries the failed cases. ``progress=True``
    shows cases done / total, the cases running and the time left.
    """
    return CampaignResults(
        _native.campaign(
            config,
            out=out,
            overwrite=overwrite,
            allow_incomplete=allow_incomplete,
            n_threads=n_threads,
            progress=progress,
        )
    )


def campaign_plan(
    config: PathLike | dict[str, Any], *, out: PathLike, overwrite: bool = False
) -> list[str]:
    """Write ``out/campaign.json`` and one self-contained case file per case; their paths."""
    return list(_native.campaign_plan(config, out=out, overwrite=overwrite))


def run_case(
    case_file: PathLike,
    *,
    out: PathLike,
    force: bool = False,
    n_threads: int | None = None,
    progress: bool = False,
) -> dict[str, Any]:
    """Run one case file into ``out/cases/``; ``{"id", "ran", "result"}``."""
    return dict(
        _native.run_case(case_file, out=out, force=force, n_threads=n_threads, progress=progress)
    )


def collect(
    out: PathLike, *, allow_incomplete: bool = False, n_threads: int | None = None
) -> CampaignResults:
    """Build the results, CSV/JSON tables and report.html of the campaign folder ``out``.

    Missing or failed cases are a ``ConfigError`` naming them, unless ``allow_incomplete=True``
    (each bin's hours are then shared by its finished seeds; see ``.incomplete``)."""
    return CampaignResults(
        _native.collect(out, allow_incomplete=allow_incomplete, n_threads=n_threads)
    )
