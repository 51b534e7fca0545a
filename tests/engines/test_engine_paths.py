"""The event engine's two code paths for large and small cells (prefetching and comparing new
neighbour lists directly, or through marks) give the same trajectory, bit for bit."""
import numpy as np
import pytest

from granwall import config
from granwall.engines import event as event_engine
from granwall.engines.event import EventDriven
from granwall.state import initial_state


def _run(cfg, prefetch_from, events):
    s = initial_state(cfg)
    old = event_engine.PREFETCH_FROM
    event_engine.PREFETCH_FROM = prefetch_from
    try:
        eng = EventDriven(cfg, s)
    finally:
        event_engine.PREFETCH_FROM = old
    assert eng.IP[event_engine.ep.I_PREFETCH] == int(eng.P >= prefetch_from)
    for _ in range(3):
        eng.advance(max_iterations=events)
    return s, eng


@pytest.mark.parametrize("overrides", [
    [],  # the default cell: spheres, walls, hemispheres
    ["wall.mu=\"inf\"", "flow.gravity=0.01", "flow.shear=0.2", "cell.Lx=12", "cell.Lz=12"],
])
def test_prefetching_path_equals_the_plain_one(overrides):
    cfg = config.load(overrides=['run.engine="event"'] + overrides)
    plain, e0 = _run(cfg, 2**40, 20_000)
    fast, e1 = _run(cfg, 1, 20_000)
    assert e1.last["crossings"] > 0 and e1.last["collisions"] > 0
    for name in ("pos", "vel", "spin", "hpos", "hvel", "counters", "clock"):
        assert np.array_equal(getattr(plain, name), getattr(fast, name)), name
