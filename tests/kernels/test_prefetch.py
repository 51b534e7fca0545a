"""The prefetch intrinsic: it compiles into a prefetch instruction and changes no value."""
import platform

import numpy as np
import pytest
from numba import njit

from granwall.kernels.prefetch import prefetch, prefetch2


@njit(cache=True)
def _gather(a, b, idx):
    s = 0.0
    for m in range(idx.shape[0]):
        prefetch(a, idx[m])
        prefetch2(b, idx[m] % b.shape[0], 1)
    for m in range(idx.shape[0]):
        s += a[idx[m], 0]
    return s


def test_prefetch_changes_nothing_and_reads_views():
    body = np.arange(64.0).reshape(8, 8)
    view = body[:, 4:7]  # a strided view, as the engine's velocities are
    cells = np.zeros((3, 4, 4))
    idx = np.array([7, 0, 3, 3, 5])
    before = body.copy(), cells.copy()
    assert _gather(view, cells, idx) == view[idx, 0].sum()
    assert np.array_equal(body, before[0]) and np.array_equal(cells, before[1])


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="x86 mnemonics")
def test_prefetch_emits_the_instruction():
    _gather(np.zeros((4, 2)), np.zeros((2, 2, 2)), np.array([1, 2]))
    asm = "\n".join(_gather.inspect_asm(sig) for sig in _gather.signatures)
    assert asm.count("prefetcht0") >= 2
