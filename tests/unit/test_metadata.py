"""The release metadata agree: pyproject's version and license, CITATION.cff, the changelog."""
from __future__ import annotations

import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_version_license_and_citation_agree():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    cff = (ROOT / "CITATION.cff").read_text()
    assert re.search(rf"^version: {re.escape(project['version'])}$", cff, re.M)
    assert re.search(rf"^license: {project['license']}$", cff, re.M)
    assert "doi: 10.1063/1.868176" in cff                     # the paper it reproduces
    assert (ROOT / "LICENSE").read_text().startswith(f"{project['license']} License")
    changelog = (ROOT / "CHANGELOG.md").read_text()
    released = re.findall(r"^## (\d+\.\d+\.\d+)", changelog, re.M)
    assert released and released[0] == project["version"]    # the newest release is this one
    assert "## Unreleased" in changelog
