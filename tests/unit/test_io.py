"""The netCDF writer: the bytes xarray writes through a path, made in memory and renamed into
place (atomic), for every dataset a run writes."""
import numpy as np
import xarray as xr

from granwall import config
from granwall.io import write_netcdf
from granwall.protocol import CaseRun


def test_netcdf_bytes_equal_xarrays_own_write(tmp_path):
    cfg = config.load(overrides=["run.settle=2", "run.measure=4"])
    run = CaseRun(cfg)
    run.run(progress_bar=False)
    datasets = [obs.result() for obs in run.observers if hasattr(obs, "result")
                and isinstance(obs.result(), xr.Dataset)]
    assert len(datasets) >= 2       # the strip profiles and the impact histograms
    for k, ds in enumerate(datasets):
        ours = write_netcdf(tmp_path / f"ours{k}.nc", ds)
        ds.to_netcdf(tmp_path / f"xr{k}.nc", engine="scipy", format="NETCDF3_64BIT")
        assert ours.read_bytes() == (tmp_path / f"xr{k}.nc").read_bytes()
        back = xr.open_dataset(ours).load()
        name = next(iter(ds.data_vars))
        np.testing.assert_array_equal(back[name].values, ds[name].values)
    assert not list(tmp_path.glob(".*.tmp"))
