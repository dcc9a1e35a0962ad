"""The progress bar class behind ``progress=True``.

In a Jupyter kernel with ipywidgets installed (the ``[progress]`` extra brings it), tqdm's notebook
widget; everywhere else, or when ipywidgets is missing, tqdm's text bar on stderr. Unlike
``tqdm.auto``, a missing ipywidgets gives no ``TqdmWarning``: the text bar is a fine fallback.
"""

from __future__ import annotations

import importlib
import sys
from typing import Any


def _in_kernel() -> bool:
    """Whether this process is a Jupyter (IPython) kernel, as tqdm.autonotebook decides it."""
    ipython = sys.modules.get("IPython")
    if ipython is None:
        return False
    try:
        shell = ipython.get_ipython()
    except Exception:  # an IPython without get_ipython, or a broken one: not a kernel
        return False
    return shell is not None and "IPKernelApp" in getattr(shell, "config", {})


def _has_ipywidgets() -> bool:
    try:
        importlib.import_module("ipywidgets")
    except ImportError:
        return False
    return True


def bar_class() -> Any:
    """The tqdm class to draw with: ``tqdm.notebook.tqdm`` in a kernel with ipywidgets, else
    ``tqdm.std.tqdm``. Raises ImportError naming the extra when tqdm is missing."""
    try:
        std = importlib.import_module("tqdm.std")
    except ImportError:
        raise ImportError(
            "progress=True needs tqdm (pip install tqdm, or windtrain[progress])"
        ) from None
    if _in_kernel() and _has_ipywidgets():
        try:
            return importlib.import_module("tqdm.notebook").tqdm
        except ImportError:
            pass
    return std.tqdm


#: What each labelled bar counts. A stage's own count: the wind synthesis counts its frequency
#: lines, the rotor its time steps, the gear its output samples, a Cp table its points, sweeps and
#: paper analyses their cases. A pipeline's bar sums its stages' counts ("steps").
_UNITS = {
    "wind": "frequencies",
    "rotor": "steps",
    "gear": "samples",
    "Cp table": "points",
    "run": "steps",
    "wind+rotor": "steps",
    "calibrate": "samples",
    "sweep": "cases",
    "stiffness grid": "cases",
    "one-factor table": "cases",
    "seeds": "cases",
    "wind bins": "cases",
    "effect runs": "cases",
    "figs 9-11": "steps",
    "case": "steps",
    "paper": "steps",
}


def unit_for(label: str) -> str:
    """The unit the bar labelled ``label`` counts (tqdm's ``unit``); ``"steps"`` if unknown."""
    return _UNITS.get(label, "steps")
