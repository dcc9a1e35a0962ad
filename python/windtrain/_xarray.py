"""xarray conversions called from the native classes (xarray is imported only here, on demand)."""

from __future__ import annotations

from typing import Any


def wind_to_xarray(field: Any) -> Any:
    """A ``WindField`` as an ``xarray.Dataset``: u, v, w on (time, y, z), like openfast-io's
    ``TurbSimFile.toDataset()`` (total velocity with shear, no tower shadow)."""
    try:
        import xarray as xr
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("to_xarray() needs xarray: pip install xarray (or windtrain[xarray])") from e
    vel = field.u
    coords = {
        "time": xr.IndexVariable("time", field.t, attrs={"units": "s", "description": "time"}),
        "y": xr.IndexVariable("y", field.y, attrs={"units": "m", "description": "lateral coordinate"}),
        "z": xr.IndexVariable("z", field.z, attrs={"units": "m", "description": "height above ground"}),
    }
    dims = ("time", "y", "z")
    names = (("u", "longitudinal"), ("v", "lateral"), ("w", "vertical"))
    data = {
        n: (dims, vel[i], {"units": "m/s", "description": f"{d} velocity"})
        for i, (n, d) in enumerate(names)
    }
    cfg = getattr(field, "config", None)
    attrs: dict[str, Any] = {"hub_mean_speed_m_s": field.hub_mean_speed_m_s, "source": "windtrain"}
    if cfg is not None:
        attrs.update(hub_height_m=cfg.hub_height_m, seed=cfg.seed)
    else:
        attrs.update(hub_height_m=field.hub_height_m, description=field.description)
    return xr.Dataset(data, coords=coords, attrs=attrs)
