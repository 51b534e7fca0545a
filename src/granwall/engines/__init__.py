"""Integrators that drive the kernels, all behind one interface (:mod:`.base`).

``ENGINES`` maps the ``run.engine`` names to the classes; :func:`make_engine` builds the one a
config names. Every engine advances a :class:`granwall.state.State` in place and returns the
bottom-wall impact records.
"""
from ..config import ConfigError, RunConfig
from ..state import State
from .base import Engine, EngineBase, material_parameters
from .event import EventDriven
from .timestep import TimeStepping

#: run.engine name -> engine class
ENGINES: dict[str, type] = {"event": EventDriven, "timestep": TimeStepping}


def make_engine(cfg: RunConfig, state: State) -> Engine:
    """The engine named by ``run.engine``, over ``state``."""
    try:
        cls = ENGINES[cfg.run.engine]
    except KeyError:
        raise ConfigError(f"run.engine: unknown engine {cfg.run.engine!r} (allowed: "
                          f"{', '.join(sorted(ENGINES))})") from None
    return cls(cfg, state)


__all__ = ["ENGINES", "Engine", "EngineBase", "EventDriven", "TimeStepping", "make_engine",
           "material_parameters"]
