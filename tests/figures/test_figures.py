"""Every figure drawn from the stored fixture (no simulation), the report on it, the campaigns,
and `granwall figure 2 --quick` end to end on a tiny override."""
from __future__ import annotations

import re
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

import matplotlib
matplotlib.use("Agg")
from matplotlib.container import ErrorbarContainer  # noqa: E402
import matplotlib.image as mpimg  # noqa: E402

from granwall import sweep  # noqa: E402
from granwall.figures import FIGURES, draw, save  # noqa: E402
from granwall.figures import campaigns as camp  # noqa: E402

FIXTURE = Path(__file__).parent / "fixture"
CAMPAIGNS = Path(camp.shipped_campaigns.__file__).parent   # shipped as package data


@pytest.fixture(scope="module")
def drawn():
    return {n: draw(n, FIXTURE) for n in FIGURES}


def test_fixture_is_small():
    size = sum(p.stat().st_size for p in FIXTURE.rglob("*") if p.is_file())
    assert 0 < size < 2e6


@pytest.mark.parametrize("number", sorted(FIGURES))
def test_figure_renders_from_fixture(drawn, number, tmp_path):
    spec, res = FIGURES[number], drawn[number]
    ax = res.fig.axes[0]
    assert ax.get_xlabel() == spec.xlabel
    assert ax.get_ylabel() == spec.ylabel
    if number == 1:
        assert ax.get_zlabel() == "y/σ"
    else:
        bars = [c for a in res.fig.axes for c in a.containers if isinstance(c, ErrorbarContainer)]
        assert len(bars) == res.n_cases >= 1          # one symbol set per case, all with data
        with_data = [ln for a in res.fig.axes for ln in a.lines if len(ln.get_xydata())]
        assert len(with_data) >= res.n_cases
        for ln in with_data:
            assert np.isfinite(np.asarray(ln.get_xydata(), dtype=float)).all(), ln.get_label()
        labels = [t.get_text() for a in res.fig.axes if a.get_legend() for t in a.get_legend().get_texts()]
        assert labels, "a legend says which symbol is which case"
        assert res.rows
    (png,) = save(res, tmp_path, number, formats=("png",))
    assert png.stat().st_size > 1000
    assert mpimg.imread(png).shape[0] > 100


def test_fig02_theory_and_right_axis(drawn):
    res = drawn[2]
    ax = res.fig.axes[0]
    assert len(ax.containers) == 4                      # mu = 0.1, 0.2, 0.3, 0.4
    assert any(a.get_ylabel() == "R" for a in ax.child_axes) or \
        any(getattr(a, "get_ylabel", lambda: "")() == "R" for a in res.fig.axes)
    assert all("Eq. (25)" in r and "dev" in r for r in res.rows)


class _Images(HTMLParser):
    def __init__(self):
        super().__init__()
        self.src = []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.src.append(dict(attrs)["src"])


def test_report_on_fixture(tmp_path):
    from granwall.report import build
    page = build(FIXTURE, tmp_path / "report", run=False, svg=False, refit=False,
                 progress=lambda *a: None)
    text = page.read_text(encoding="utf-8")
    parser = _Images()
    parser.feed(text)
    assert len(parser.src) == len(FIGURES)
    for src in parser.src:
        assert not re.match(r"^(/|https?:)", src)       # relative: opens with no server
        img = mpimg.imread(page.parent / src)
        assert img.shape[0] > 100 and img.shape[1] > 100
    assert "Refit of the paper" in text and "<table>" in text
    assert "seeds" in text and "engine" in text and "tolerance" in text and "wall time" in text


@pytest.mark.slow
def test_report_refit_section_on_fixture():
    from granwall.report import refit_html
    text = refit_html(FIXTURE, None)
    assert "<table>" in text and "a1" in text and "paper" in text


def test_copied_campaigns_equal_their_sources():
    for path in sorted(CAMPAIGNS.glob("fig*.toml")):
        first = path.read_text().splitlines()[1]
        m = re.search(r"Same runs as (fig\w+)\.toml", first)
        if m:
            a = sweep.load_matrix(path)
            b = sweep.load_matrix(CAMPAIGNS / f"{m.group(1)}.toml")
            assert (a.base, a.axes, a.zip, a.series) == (b.base, b.axes, b.zip, b.series), path


def test_every_data_figure_has_a_campaign_and_quick_is_small():
    for n in range(2, 34):
        assert (CAMPAIGNS / f"fig{n:02d}.toml").is_file()
        for name in FIGURES[n].campaigns:
            q = camp.load(name, quick=True)
            assert q.base["run"]["measure"] <= 10 and q.base["run"]["settle"] <= 10
            if q.series:
                assert len(q.axes[q.series]) <= 5
            assert q.n_points() <= 30


def test_quick_subset_keeps_turning_point():
    up_down = [0.05, 0.1, 0.2, 0.7, 2.0, 0.7, 0.2, 0.05]
    s = camp._subset(up_down, 3)
    assert s[0] == 0.05 and 2.0 in s and s[-1] == 0.05
    assert camp._subset([1, 2, 3, 4, 5, 6, 7], 3) == [1, 4, 7]


def test_cli_figure_2_quick_end_to_end(tmp_path):
    from granwall.cli import main
    rc = main(["figure", "2", "--quick", "--quiet", "--results", str(tmp_path),
               "--set", "run.settle=3", "--set", "run.steady=1.5", "--set", "run.measure=4"])
    assert rc == 0
    assert (tmp_path / "figures" / "fig02.png").is_file()
    assert (tmp_path / "figures" / "fig02.svg").is_file()
    assert (tmp_path / "fig02.quick" / "results.csv").is_file()
    # a second call reuses the results: no point runs again
    done = sorted(p.stat().st_mtime for p in (tmp_path / "fig02.quick").rglob("done.json"))
    assert main(["figure", "2", "--quick", "--quiet", "--results", str(tmp_path), "--set",
                 "run.settle=3", "--set", "run.steady=1.5", "--set", "run.measure=4"]) == 0
    assert done == sorted(p.stat().st_mtime for p in (tmp_path / "fig02.quick").rglob("done.json"))
