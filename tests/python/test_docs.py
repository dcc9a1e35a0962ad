"""The first snippet of docs/python.md (a paper figure in four lines) runs as written."""

import re
from pathlib import Path


def test_first_docs_snippet_runs():
    import pytest

    pytest.importorskip("matplotlib")
    text = (Path(__file__).resolve().parents[2] / "docs" / "python.md").read_text()
    first = re.findall(r"```python\n(.*?)```", text, flags=re.S)[0]
    ns: dict = {}
    exec(compile(first, "docs/python.md", "exec"), ns)
    assert {"revolution", "scenario"} <= set(ns)
    assert len(ns["revolution"]["cases"]) == 3
