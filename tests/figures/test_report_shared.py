"""``granwall report``'s full runs: every campaign's points on one dask client and each figure
drawn there as a task as soon as its campaigns are done give the page and the results of the
campaigns run one by one and drawn in this process (tiny stand-ins of the campaigns, through
``GRANWALL_CAMPAIGNS``)."""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from granwall.figures import campaigns as camp
from granwall.series import TIMING_KEYS

RUN = """[base.run]
settle = 3
steady = 1.5
measure = 4
seed = 1994
[base.measure]
histogram_impacts = 2000
"""
#: the shapes of fig02 (series of U at several mu) and fig12 (one series, mu = inf)
TINY = {
    "fig02": 'series = "flow.shear"\n[base]\nwall = {e = 0.9, beta0 = 0.0}\n' + RUN
             + '[axes]\n"wall.mu" = [0.1, 0.4]\n"flow.shear" = [0.2, 1.4]\n',
    "fig12": 'series = "flow.shear"\n[base]\nwall = {e = 0.9, beta0 = 0.0}\n' + RUN
             + '[axes]\n"wall.mu" = [inf]\n"flow.shear" = [0.5, 2.0]\n',
}
FIGS = [12]           # it reads both campaigns


@pytest.fixture
def tiny_campaigns(tmp_path, monkeypatch):
    d = tmp_path / "campaigns"
    d.mkdir()
    for name, text in TINY.items():
        (d / f"{name}.toml").write_text(text)
    monkeypatch.setenv("GRANWALL_CAMPAIGNS", str(d))
    return d


def _summaries(results) -> dict:
    out = {}
    for p in sorted(Path(results).glob("*/points/*/summary.json")):
        s = json.loads(p.read_text())
        out[str(p.relative_to(results))] = {k: v for k, v in s.items() if k not in TIMING_KEYS}
    return out


def _figures_part(page: Path) -> str:
    """The page from the figure index to the refit: all but its build time and the run table."""
    text = page.read_text()
    return text[text.index("<ul style"):text.index("<section><h2>Runs")]


def test_report_on_one_client_equals_campaign_by_campaign(tiny_campaigns, tmp_path):
    from granwall.report import build
    ref = tmp_path / "ref"
    for name in TINY:
        camp.ensure(name, ref, serial=True, progress_bar=False)
    page_ref = build(ref, tmp_path / "rep_ref", numbers=FIGS, run=False, svg=False)

    shared = tmp_path / "shared"
    said = []
    page = build(shared, tmp_path / "rep", numbers=FIGS, run=True, workers=2, svg=False,
                 progress=said.append)
    assert _summaries(shared) == _summaries(ref) and len(_summaries(ref)) == 6
    assert _figures_part(page) == _figures_part(page_ref)
    assert sorted(said) == sorted([f"campaign {n} done" for n in TINY]
                                  + [f"Fig. {n} drawn" for n in FIGS])
    for n in FIGS:
        assert (tmp_path / "rep" / f"fig{n:02d}.png").stat().st_size > 10_000
    timings = json.loads((tmp_path / "rep" / "timings.json").read_text())
    assert set(timings["figures_s"]) == {str(n) for n in FIGS}
    assert re.search(r"2 campaigns, 6 points", page.read_text())

    # complete now: a second report runs nothing and draws the same page
    before = sorted(p.stat().st_mtime_ns for p in shared.rglob("done.json"))
    page2 = build(shared, tmp_path / "rep2", numbers=FIGS, run=True, workers=1, svg=False,
                  progress=lambda s: None)
    assert sorted(p.stat().st_mtime_ns for p in shared.rglob("done.json")) == before
    assert _figures_part(page2) == _figures_part(page_ref)
