"""Observers: wall fluxes, strip profiles, impact histograms; accumulate, then finalize.

The three built-in observers register here, in the order they act and report (see
:mod:`.base` for the protocol and how to add one).
"""
from .base import Observer, observers_for, register_observer, unregister_observer
from .histograms import ImpactHistogram
from .profiles import StripProfiles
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


__all__ = ["ImpactHistogram", "Observer", "StripProfiles", "WallFluxes", "observers_for",
           "register_observer", "unregister_observer"]
