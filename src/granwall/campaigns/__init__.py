"""The campaign files shipped with granwall: one sweep matrix per figure of the paper
(``figNN.toml``), the paper's 400-point matrix (``paper_matrix.toml``) and a small one to try
(``quick_matrix.toml``).

They are package data, read with :mod:`importlib.resources`, so they are found wherever granwall
is installed (a wheel, an editable install, a clone). Wherever a command takes a campaign, it takes
either the name of a shipped one (``fig02``, ``quick_matrix``) or the path of a TOML file of the
user's own; an existing file wins over a shipped name.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..config import ConfigError


def names() -> list[str]:
    """Names of the shipped campaigns (file stems), sorted."""
    return sorted(p.name[:-5] for p in resources.files(__name__).iterdir()
                  if p.name.endswith(".toml"))


def shipped(name: str) -> Path | None:
    """The file of shipped campaign ``name`` (with or without ``.toml``), or None."""
    stem = name[:-5] if name.endswith(".toml") else name
    if not stem or "/" in stem or "\\" in stem:
        return None
    res = resources.files(__name__) / f"{stem}.toml"
    # wheels and source trees install as plain folders, so the resource is a real file
    return Path(str(res)) if res.is_file() else None


def resolve(name_or_path, what: str = "campaign") -> Path:
    """The TOML file meant by ``name_or_path``: an existing file, else a shipped campaign.

    Raises
    ------
    ConfigError
        Neither exists; the message lists the shipped names.
    """
    p = Path(name_or_path)
    if p.is_file():
        return p
    found = shipped(str(name_or_path))
    if found is not None:
        return found
    raise ConfigError(f"{what} {str(name_or_path)!r} does not exist and names no shipped "
                      f"campaign (a path to a TOML file, or one of: {', '.join(names())})")
