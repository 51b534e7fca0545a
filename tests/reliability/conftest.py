"""Fixtures of the reliability tests."""
import pytest

from granwall.cli import main
from reliability_helpers import TINY


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory):
    """A finished tiny run folder (made once per session)."""
    out = tmp_path_factory.mktemp("tiny") / "run"
    assert main(["run", "--out", str(out), "--quiet", *TINY]) == 0
    return out
