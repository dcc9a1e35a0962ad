"""How the native module's warnings reach the user: ``WindtrainWarning``, once per process for
each distinct message, attributed to the user's line.

The Rust layer calls :func:`emit` with the sentences a computation produced (a wind field's
sigma shortfall, a wrapped field, a mesh stiffness far from ISO 6336, ...), after dropping the
ones the paper's own documented defaults give (docs/model.md, deviation 20). A message already
shown in this process is not shown again (a notebook that builds a hundred gear models with the
same odd stiffness hears about it once); :func:`_forget` clears that memory, for tests. The
``stacklevel`` points past every frame of the ``windtrain`` package, so the warning names the
user's cell or script line, not ``windtrain/_api.py``.
"""

from __future__ import annotations

import os
import sys
import warnings
from collections.abc import Iterable

#: The folder of the windtrain package: frames whose file lies in it are the library's own.
_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__)) + os.sep

#: Messages already shown in this process.
_SHOWN: set[str] = set()


def _user_stacklevel() -> int:
    """The ``stacklevel`` of the first caller frame outside the windtrain package, counted from
    :func:`emit`'s caller (``warnings.warn`` inside :func:`emit` is level 1)."""
    frame = sys._getframe(1)  # emit's own frame
    level = 1
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(_PACKAGE_DIR):
        frame = frame.f_back  # type: ignore[assignment]
        level += 1
    return level


def emit(messages: Iterable[str]) -> None:
    """Warn each message not yet shown in this process, as ``WindtrainWarning`` at the user's
    line."""
    from windtrain._windtrain import WindtrainWarning

    level = _user_stacklevel()
    for m in messages:
        if m in _SHOWN:
            continue
        _SHOWN.add(m)
        warnings.warn(m, WindtrainWarning, stacklevel=level)


def _forget() -> None:
    """Forget which messages were shown (for tests that check a warning is given)."""
    _SHOWN.clear()
