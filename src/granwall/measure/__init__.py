"""Observers: wall fluxes, strip profiles, impact histograms; accumulate, then finalize.

The built-in observers register here, in the order they act and report (see
:mod:`.base` for the protocol and how to add one).
"""
from .base import Observer, observers_for, register_observer, unregister_observer
from .histograms import ImpactHistogram
from .profiles import StripProfiles
from .trajectory import TrajectoryWriter
from .wall import WallFluxes


@register_observer
def _wall(cfg) -> WallFluxes:
    return WallFluxes.from_config(cfg)


@register_observer
def _profiles(cfg) -> StripProfiles:
    return StripProfiles.from_config(cfg)


@register_observer
def _histograms(cfg):
    # N_c = 0 switches the histograms off
    return ImpactHistogram.from_config(cfg) if cfg.measure.histogram_impacts > 0 else None


@register_observer
def _trajectory(cfg):
    # output.trajectory_every = 0 (the default) writes no trajectory.gsd
    return TrajectoryWriter.from_config(cfg)


__all__ = ["ImpactHistogram", "Observer", "StripProfiles", "TrajectoryWriter", "WallFluxes",
           "observers_for", "register_observer", "unregister_observer"]
