"""The paper's steady-state recipe (II.D) built from an engine and observers, with checkpoints.

A run is a list of phases, each a number of bottom-wall collisions per particle (the paper's
clock): ``settle`` (run.settle, discarded) then ``measure`` (run.measure, observed). The measured
phase is cut into realizations spaced by ``measure.sample_interval`` wall collisions per particle
(1/3 in the paper); after each the observers sample the state, and realizations are grouped into
``run.batches`` batches for the standard errors.

The engine runs inside numba between two realizations; control returns to Python only at those
boundaries, which is where progress is shown and checkpoints are written.
"""
from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from . import __version__
from . import config as config_mod
from .config import RunConfig
from .io import read_npz, write_json, write_npz
from .measure.histograms import ImpactHistogram
from .measure.profiles import StripProfiles
from .measure.wall import WallFluxes
from .state import (COUNT_BOTTOM, COUNT_HEMI_HEMI, COUNT_HEMISPHERE, COUNT_SLIDING_BOTTOM,
                    COUNT_SPHERE_SPHERE, COUNT_STEPS, COUNT_TOP_FLAT, State, initial_state)
from .state import ADAPT_OVERLAP_TOTAL, ADAPT_OVERLAP_TOTAL_COUNT

SUMMARY_FILE = "summary.json"
CHECKPOINT_FILE = "state.npz"


def make_engine(cfg: RunConfig, state: State):
    """The engine named by ``run.engine``."""
    if cfg.run.engine == "timestep":
        from .engines.timestep import TimeStepping
        return TimeStepping(cfg, state)
    if cfg.run.engine == "event":
        from .engines.event import EventDriven
        return EventDriven(cfg, state)
    raise config_mod.ConfigError(f"run.engine: unknown engine {cfg.run.engine!r}")


def default_observers(cfg: RunConfig) -> list:
    """The observers of a run: wall fluxes and strip profiles (II.E), impact histograms (IV.B;
    none when ``measure.histogram_impacts`` is 0), plus any registered in ``OBSERVER_FACTORIES``."""
    c = cfg.cell
    obs = [WallFluxes(c.Lx * c.Lz, cfg.run.batches, cfg.measure.strip_width,
                      (cfg.wall.e, cfg.wall.mu, cfg.wall.beta0)),
           StripProfiles.from_config(cfg)]
    if cfg.measure.histogram_impacts > 0:
        obs.append(ImpactHistogram.from_config(cfg))
    for factory in OBSERVER_FACTORIES:
        o = factory(cfg)
        if o is not None:       # None: not wanted by this config
            obs.append(o)
    return obs


#: callables cfg -> observer or None, appended to every run
OBSERVER_FACTORIES: list[Callable] = []
from .measure.trajectory import TrajectoryWriter  # noqa: E402
OBSERVER_FACTORIES.append(TrajectoryWriter.from_config)


@dataclass
class Progress:
    """Where a run stands: phase index and wall impacts done in that phase."""

    phase: int = 0
    impacts: int = 0
    realization: int = 0
    engine_seconds: float = 0.0
    phase_start_time: float = -1.0
    last_rate: float = 0.0          # bottom-wall impacts per unit time in the previous phase
    sample_dt: float = 0.0          # simulation time between two realizations
    collisions_at_measure: int = 0
    counters_at_measure: list = field(default_factory=list)
    tc_collisions: int = 0          # collisions made elastic by the event engine's TC model

    def to_array(self) -> np.ndarray:
        return np.array(json.dumps(self.__dict__))

    @classmethod
    def from_array(cls, a) -> "Progress":
        return cls(**json.loads(str(a)))


def total_collisions(counters: np.ndarray) -> int:
    """All collisions resolved: sphere-sphere, walls, hemispheres and hemisphere-hemisphere."""
    return int(counters[[COUNT_SPHERE_SPHERE, COUNT_BOTTOM, COUNT_TOP_FLAT, COUNT_HEMISPHERE,
                         COUNT_HEMI_HEMI]].sum())


def sphere_collisions(counters: np.ndarray) -> int:
    return int(counters[[COUNT_SPHERE_SPHERE, COUNT_BOTTOM, COUNT_TOP_FLAT,
                         COUNT_HEMISPHERE]].sum())


class CaseRun:
    """One steady point: settle, then measure, writing ``summary.json`` and ``state.npz``.

    Parameters
    ----------
    cfg : RunConfig
    state : State, optional
        Initial state (default: :func:`granwall.state.initial_state` from the seed). A series
        passes the final state of its previous point here.
    out : path, optional
        Folder of the results and checkpoints; nothing is written when None.
    phases : list of (name, wall collisions per particle), optional
        Default ``[("settle", run.settle), ("measure", run.measure)]``; exactly one phase must be
        named "measure".
    """

    def __init__(self, cfg: RunConfig, state: Optional[State] = None, out=None,
                 phases: Optional[list] = None):
        self.cfg = cfg
        self.state = state if state is not None else initial_state(cfg)
        self.out = Path(out) if out is not None else None
        self.phases = phases if phases is not None else [("settle", cfg.run.settle),
                                                         ("measure", cfg.run.measure)]
        if [p[0] for p in self.phases].count("measure") != 1:
            raise ValueError("a run needs exactly one 'measure' phase")
        self.observers = default_observers(cfg)
        for obs in self.observers:   # observers that write as they go need the folder now
            if self.out is not None and hasattr(obs, "bind"):
                obs.bind(self.out)
        self.engine = make_engine(cfg, self.state)
        self.progress = Progress()
        n = self.state.n
        self.sample_chunk = max(1, int(round(cfg.measure.sample_interval * n)))
        self.n_realizations = max(cfg.run.batches,
                                  int(round(cfg.run.measure / cfg.measure.sample_interval)))
        self._last_checkpoint = time.monotonic()

    # ---- checkpoints ------------------------------------------------------------------
    def checkpoint(self) -> None:
        """Write state, config, progress and observer accumulators atomically to state.npz."""
        if self.out is None:
            return
        arrays = {f"state_{k}": v for k, v in self.state.snapshot().items()}
        arrays["config"] = np.array(json.dumps(self.cfg.to_dict()))
        arrays["progress"] = self.progress.to_array()
        arrays["phases"] = np.array(json.dumps(self.phases))
        for obs in self.observers:
            for k, v in obs.state_dict().items():
                arrays[f"obs_{obs.name}_{k}"] = v
        write_npz(self.out / CHECKPOINT_FILE, arrays)
        self._last_checkpoint = time.monotonic()

    @classmethod
    def resume(cls, out) -> "CaseRun":
        """Continue a run from ``out/state.npz`` exactly where its last checkpoint left it."""
        out = Path(out)
        path = out / CHECKPOINT_FILE
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no checkpoint to resume from")
        data = read_npz(path)
        cfg = config_mod.from_dict(json.loads(str(data["config"])))
        state = State.from_snapshot({k[6:]: v for k, v in data.items() if k.startswith("state_")})
        phases = [tuple(p) for p in json.loads(str(data["phases"]))]
        run = cls(cfg, state=state, out=out, phases=phases)
        run.progress = Progress.from_array(data["progress"])
        for obs in run.observers:
            prefix = f"obs_{obs.name}_"
            d = {k[len(prefix):]: v for k, v in data.items() if k.startswith(prefix)}
            if d:
                obs.load_state_dict(d)
        return run

    # ---- running ----------------------------------------------------------------------
    def run(self, progress_bar: bool = True) -> dict:
        """Run the remaining phases; returns the summary (also written to summary.json)."""
        self.engine.warm_up()
        n = self.state.n
        total = sum(int(round(p[1] * n)) for p in self.phases)
        done_before = sum(int(round(p[1] * n)) for p in self.phases[:self.progress.phase])
        bar = None
        if progress_bar:
            from tqdm import tqdm
            bar = tqdm(total=total / n, unit="wall coll/particle", dynamic_ncols=True,
                       initial=(done_before + self.progress.impacts) / n,
                       bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} [{elapsed}<{remaining}]")
        try:
            while self.progress.phase < len(self.phases):
                name, length = self.phases[self.progress.phase]
                target = int(round(length * n))
                if bar is not None:
                    bar.set_description(name)
                if self.progress.phase_start_time < 0:
                    self.progress.phase_start_time = self.state.time
                if name == "measure":
                    self._measure(target, bar)
                else:
                    self._settle(target, bar)
                elapsed = self.state.time - self.progress.phase_start_time
                if name != "measure" and elapsed > 0 and self.progress.impacts > 0:
                    self.progress.last_rate = self.progress.impacts / elapsed
                self.progress.phase += 1
                self.progress.impacts = 0
                self.progress.phase_start_time = -1.0
                self.checkpoint()
        finally:
            if bar is not None:
                bar.close()
        summary = self.summary()
        if self.out is not None:
            write_json(self.out / SUMMARY_FILE, summary)
            for obs in self.observers:
                writer = getattr(obs, "write", None)
                if writer is not None:
                    writer(self.out, self.cfg)
        return summary

    def _advance(self, n_impacts: int = 2**62, until: float = float("inf")) -> np.ndarray:
        """Run the engine to ``n_impacts`` wall impacts or time ``until``; keep the books."""
        t0 = time.perf_counter()
        tc0 = getattr(self.engine, "tc_collisions", 0)
        impacts = self.engine.advance(n_impacts, until=until)
        self.progress.engine_seconds += time.perf_counter() - t0
        self.progress.tc_collisions += getattr(self.engine, "tc_collisions", 0) - tc0
        self.progress.impacts += len(impacts)
        return impacts

    def _maybe_checkpoint(self) -> None:
        if time.monotonic() - self._last_checkpoint >= self.cfg.run.checkpoint_every_s:
            self.checkpoint()

    def _settle(self, target: int, bar) -> None:
        chunk = max(1, self.state.n)
        while self.progress.impacts < target:
            imp = self._advance(min(chunk, target - self.progress.impacts))
            if bar is not None:
                _advance_bar(bar, len(imp) / self.state.n)
            self._maybe_checkpoint()

    def _measure(self, target: int, bar) -> None:
        """Realizations at fixed intervals of simulation time, worth ``sample_interval`` wall
        collisions per particle at the impact rate of the previous phase (a probe of N
        impacts when there is none): sampling when an impact count is reached would always
        catch a sphere at the wall."""
        p = self.progress
        if p.impacts == 0 and p.realization == 0:
            if p.last_rate <= 0:
                t0 = self.state.time
                probe = self._advance(max(self.state.n, 10))
                p.impacts = 0
                p.last_rate = len(probe) / max(self.state.time - t0, 1e-300)
            p.sample_dt = self.sample_chunk / p.last_rate
            for obs in self.observers:
                obs.start(self.state.time)
            p.counters_at_measure = [int(c) for c in self.state.counters]
            p.collisions_at_measure = total_collisions(self.state.counters)
            self.state.adapt[ADAPT_OVERLAP_TOTAL] = 0.0
            self.state.adapt[ADAPT_OVERLAP_TOTAL_COUNT] = 0.0
        nb = self.cfg.run.batches
        while p.realization < self.n_realizations:
            imp = self._advance(until=self.state.time + p.sample_dt)
            for obs in self.observers:
                obs.record(imp, self.state.time)
            for obs in self.observers:
                obs.sample(self.state)
            p.realization += 1
            batch = min(p.realization * nb // self.n_realizations, nb - 1)
            for obs in self.observers:
                while obs.batch < batch:
                    obs.next_batch()
            if bar is not None:  # the measured phase counts realizations
                _advance_bar(bar, target / self.state.n / self.n_realizations)
            self._maybe_checkpoint()

    # ---- results ----------------------------------------------------------------------
    def summary(self) -> dict:
        s = self.state
        p = self.progress
        out: dict = {}
        for obs in self.observers:
            out.update(obs.summary() if hasattr(obs, "summary") else obs.result())
        coll = total_collisions(s.counters)
        secs = p.engine_seconds
        c0 = np.array(p.counters_at_measure or [0] * len(s.counters))
        overlap_n = s.adapt[ADAPT_OVERLAP_TOTAL_COUNT]
        out.update({
            "n_particles": s.n,
            "n_hemispheres": s.n_hemispheres,
            "collisions": coll,
            "sphere_collisions": sphere_collisions(s.counters),
            "wall_collisions": int(s.counters[COUNT_BOTTOM]),
            "collisions_by_kind": {
                "sphere_sphere": int(s.counters[COUNT_SPHERE_SPHERE]),
                "bottom_wall": int(s.counters[COUNT_BOTTOM]),
                "top_plane": int(s.counters[COUNT_TOP_FLAT]),
                "sphere_hemisphere": int(s.counters[COUNT_HEMISPHERE]),
                "hemisphere_hemisphere": int(s.counters[COUNT_HEMI_HEMI]),
            },
            "measured_collisions": coll - total_collisions(c0),
            "measured_sliding_bottom": int(s.counters[COUNT_SLIDING_BOTTOM] -
                                           c0[COUNT_SLIDING_BOTTOM]),
            "steps": int(s.counters[COUNT_STEPS]),
            "tc_collisions": int(p.tc_collisions),
            "tc_fraction": p.tc_collisions / max(sphere_collisions(s.counters), 1),
            "time": s.time,
            "dt": float(s.clock[1]),
            # the event engine never overlaps: its mean overlap is 0, not undefined
            "mean_overlap": (float(s.adapt[ADAPT_OVERLAP_TOTAL] / overlap_n) if overlap_n
                             else 0.0 if self.cfg.run.engine == "event" else float("nan")),
            "elapsed_s": secs,
            "collisions_per_s": coll / secs if secs > 0 else float("nan"),
            "sphere_collisions_per_s": sphere_collisions(s.counters) / secs if secs > 0
            else float("nan"),
            "engine": self.cfg.run.engine,
            "seed": self.cfg.run.seed,
            "version": __version__,
            "config": self.cfg.to_dict(),
        })
        return out


def _advance_bar(bar, amount: float) -> None:
    """Advance a progress bar without passing its total (tqdm cannot format that)."""
    bar.update(max(0.0, min(amount, bar.total - bar.n)))


def run_case(cfg: RunConfig, out=None, state: Optional[State] = None,
             progress_bar: bool = False) -> dict:
    """Run one steady point of ``cfg`` (settle + measure) and return its summary."""
    return CaseRun(cfg, state=state, out=out).run(progress_bar=progress_bar)
