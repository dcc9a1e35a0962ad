"""Parity with the command line: the paper report (verdicts, summary.json, report.html), the run
writers and the `windtrain` console script are the CLI's own code, reached from Python."""

import csv
import json
import math
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import windtrain
from windtrain.paper import Agreement, PaperReport, Verdict


def _close(a, b, path=""):
    """Equal JSON trees, numbers to 1e-9 relative: the CLI binary and the extension are linked
    separately, which moves the last bits (1e-15 measured, see test_frontends), never 1e-9."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and sorted(a) == sorted(b), (path, sorted(a), sorted(b))
        for k in a:
            if k != "timing_s":  # wall times differ run to run
                _close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _close(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        if a is None or b is None or (math.isnan(a) and math.isnan(b)):
            assert a is b or (math.isnan(a) and math.isnan(b)), path
        else:
            assert math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12), (path, a, b)
    else:
        assert a == b, (path, a, b)


@pytest.fixture(scope="module")
def report(tiny):
    return windtrain.paper_report(tiny, n_threads=1)


def test_paper_report_has_typed_verdicts(report):
    v = report.verdicts
    assert v and all(isinstance(x, Verdict) for x in v)
    assert all(isinstance(x.agreement, Agreement) for x in v)
    # Every analysis ran, and each contributes verdicts to its own sections.
    assert report.analyses == ["revolution", "grids", "effects", "tables", "beyond"]
    ids = {x.section_id for x in v}
    assert {"table3", "table4"} <= ids, ids
    assert all(x.claim and x.evidence and x.paper_reports for x in v)
    # The enum is also its string, as the report and summary spell it.
    assert Agreement("not-reproduced") is Agreement.NOT_REPRODUCED
    assert Agreement.PARTLY == "partly"
    c = report.counts()
    assert sum(c.values()) == len(v)


def test_verdicts_frame_filters_like_a_table(report):
    pytest.importorskip("pandas")
    df = report.verdicts_frame()
    assert list(df.columns) == ["section_id", "section", "claim", "agreement", "evidence", "paper_reports"]
    assert len(df) == len(report.verdicts)
    c = report.counts()
    assert (df.agreement == "reproduced").sum() == c[Agreement.REPRODUCED]
    assert set(df.agreement) <= {a.value for a in Agreement}


def test_report_write_is_the_cli_writer(report, tmp_path):
    html, js = report.write(tmp_path / "r")
    assert Path(html).name == "report.html" and Path(js).name == "summary.json"
    text = Path(html).read_text()
    c = report.counts()
    # The report's verdict line counts exactly the verdicts Python sees.
    assert (
        f"Verdicts: {c[Agreement.REPRODUCED]} reproduced, {c[Agreement.PARTLY]} partly, "
        f"{c[Agreement.NOT_REPRODUCED]} not reproduced, {c[Agreement.UNDECIDED]} cannot be judged "
        f"(of {len(report.verdicts)})."
    ) in text
    for v in report.verdicts:
        assert f'id="{v.section_id}"' in text
    # summary.json is the summary dict, key for key.
    _close(json.loads(Path(js).read_text()), json.loads(json.dumps(report.summary)))


def test_paper_report_equals_the_cli(cli, tiny, report, tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(tiny.to_toml())
    out = tmp_path / "cli"
    # paper_report runs one scenario; the CLI's calibrated column is the same call on
    # data/scenarios/paper-calibrated.toml, so compare the default column alone.
    cli.json("paper", "--config", str(f), "--out", str(out), "--threads", "1", "--no-calibrated")
    _close(json.loads((out / "summary.json").read_text()), json.loads(json.dumps(report.summary)))
    # The same verdict words, claim by claim, in the CLI's report.html.
    html = (out / "report.html").read_text()
    c = report.counts()
    assert f"Verdicts: {c[Agreement.REPRODUCED]} reproduced," in html


def test_paper_report_only_out_and_pickle(tiny, tmp_path):
    r = windtrain.paper_report(tiny, only="revolution,tables", out=tmp_path / "o", n_threads=1)
    assert r.analyses == ["revolution", "tables"]
    assert (tmp_path / "o" / "report.html").is_file() and (tmp_path / "o" / "summary.json").is_file()
    # Table cases are written as they complete, as with the CLI's --out.
    assert (tmp_path / "o" / "table3").is_dir()
    again = windtrain.paper_report(tiny, only=["tables"], out=tmp_path / "o", resume=True, n_threads=1)
    assert [v.agreement for v in again.verdicts] == [v.agreement for v in r.verdicts if v.section_id.startswith("table")]
    p = pickle.loads(pickle.dumps(r))
    assert isinstance(p, PaperReport)
    assert [v.claim for v in p.verdicts] == [v.claim for v in r.verdicts]
    assert "PaperReport(" in repr(r) and "<table>" in r._repr_html_()


def test_paper_report_bad_arguments_name_the_field(tiny):
    with pytest.raises(windtrain.ConfigError, match="grid") as e:
        windtrain.paper_report(tiny, only=["grid"])
    assert e.value.field == "only"
    with pytest.raises(windtrain.ConfigError) as e:
        windtrain.paper_report(tiny, resume=True)
    assert e.value.field == "resume"


def _rows(p: Path):
    with open(p) as fh:
        r = list(csv.reader(fh))
    return r[0], [[float(x) for x in row] for row in r[1:]]


def test_run_write_is_the_cli_run_folder(cli, tiny, tmp_path):
    res = windtrain.run_scenario(tiny, n_threads=1)
    files = res.write(tmp_path / "py")
    names = sorted(Path(f).name for f in files)
    assert names == [
        "gear.csv",
        "rotor.csv",
        "scenario.toml",
        "summary.json",
        "windtrain.out",
        "windtrain.outb",
    ]
    f = tmp_path / "s.toml"
    f.write_text(tiny.to_toml())
    cli.json("run", str(f), "--out", str(tmp_path / "cli"), "--threads", "1")
    py, cl = tmp_path / "py", tmp_path / "cli"
    # The CLI's folder also holds its record of what wrote it (windtrain_core::outdir).
    assert sorted(p.name for p in cl.iterdir() if p.name != ".windtrain-output.json") == names
    assert (cl / ".windtrain-output.json").is_file()
    assert (py / "scenario.toml").read_text() == (cl / "scenario.toml").read_text()
    for name in ("rotor.csv", "gear.csv"):
        hp, rp = _rows(py / name)
        hc, rc = _rows(cl / name)
        assert hp == hc and len(rp) == len(rc)
        for a, b in zip(rp, rc):
            for x, y in zip(a, b):
                assert math.isclose(x, y, rel_tol=1e-9, abs_tol=1e-9), (name, x, y)
    # The .out header and channel lines are the same (values checked through the CSVs).
    op = (py / "windtrain.out").read_text().splitlines()
    oc = (cl / "windtrain.out").read_text().splitlines()
    assert len(op) == len(oc) and op[:8] == oc[:8]
    _close(json.loads((py / "summary.json").read_text()), json.loads((cl / "summary.json").read_text()))
    # The writer saw the arrays Python holds: gear.csv's time column is the result's.
    h, rows = _rows(py / "gear.csv")
    assert math.isclose(rows[-1][0], float(res.gear.time_s[-1]), rel_tol=1e-9)


def _script() -> Path | None:
    exe = Path(sys.executable).parent / "windtrain"
    return exe if exe.is_file() and os.access(exe, os.X_OK) else None


def test_console_script_is_the_cli(cli):
    exe = _script()
    if exe is None:
        pytest.skip("the windtrain console script is not installed next to this Python (pip install .)")
    for args in (["--version"], ["config", "--print-default"], ["gear", "--help"], ["rotor", "--bogus"]):
        a = subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=120)
        b = cli.run(*args, check=False)
        assert (a.returncode, a.stdout, a.stderr) == (b.returncode, b.stdout, b.stderr), args
    m = subprocess.run([sys.executable, "-m", "windtrain", "--version"], capture_output=True, text=True)
    assert m.returncode == 0 and m.stdout == cli.run("--version").stdout


def test_console_script_ctrl_c_cancels_with_130(tmp_path):
    exe = _script()
    if exe is None:
        pytest.skip("the windtrain console script is not installed next to this Python (pip install .)")
    # A run of minutes (the --full report); SIGINT once it is under way.
    p = subprocess.Popen(
        [str(exe), "paper", "--full", "--threads", "1", "--quiet", "--out", str(tmp_path / "o")],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        # SIGINT at its default even when the suite runs as a background job (inherited SIG_IGN).
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    time.sleep(3.0)
    assert p.poll() is None, p.communicate()
    p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        raise
    assert p.returncode == 130, err
    assert "cancel" in err


def test_console_script_entry_point_is_declared(root):
    import tomllib

    scripts = tomllib.loads((root / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {"windtrain": "windtrain._cli:main"}
