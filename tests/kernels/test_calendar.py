"""The tournament-tree calendar against a brute-force minimum, ties included."""
import numpy as np
import pytest

from granwall.kernels.calendar import (GROUP, tree_fanout_leaves, tree_init, tree_root,
                                       tree_rows, tree_size, tree_update)


def _consistent(tree, P, keys):
    """Every group's node holds the smallest key of its GROUP leaves and the lowest such leaf,
    and every node above the winner of its four children (the leftmost one on ties)."""
    G, G4 = P // GROUP, tree_fanout_leaves(P)
    assert tree[0, 0] == G4
    leaves = tree[2 * G4:2 * G4 + P // 2].reshape(-1)
    assert np.array_equal(leaves, keys[:P, 0])
    for g in range(G):
        block = leaves[GROUP * g:GROUP * (g + 1)]
        best = block.min()
        assert tree[G4 + g, 0] == best
        assert tree[G4 + g, 1] == GROUP * g + int(np.flatnonzero(block == best)[0]), g
    assert np.all(tree[G4 + G:2 * G4, 0] == np.inf)  # padding groups never win
    lo = G4
    while lo > 1:
        lo //= 4
        for k in range(lo, 2 * lo):
            kids = tree[4 * k:4 * k + 4]
            want = kids[int(np.argmin(kids[:, 0]))]  # argmin: the first of equal minima
            assert tree[k, 0] == want[0] and tree[k, 1] == want[1], k


def test_size_and_layout():
    assert [tree_size(n) for n in (0, 1, 16, 17, 1000)] == [16, 16, 16, 32, 1024]
    assert [tree_fanout_leaves(P) for P in (16, 32, 64, 256, 2**20)] == [4, 4, 16, 64, 4**9]
    for P in (16, 1024, 2**20):
        # the leaves start on a cache line (the array itself does, see engines.event._zeros)
        assert (2 * tree_fanout_leaves(P) * 16) % 64 == 0
        assert tree_rows(P) == 2 * tree_fanout_leaves(P) + P // 2


@pytest.mark.parametrize("n", [1, 2, 3, 7, 9, 17, 64, 1000])
def test_root_is_the_smallest_key_with_the_smallest_index(n):
    rng = np.random.default_rng(n)
    P = tree_size(n)
    keys = np.full((P, 1), np.inf)
    keys[:n, 0] = rng.random(n).round(1)  # coarse keys: many ties
    tree = np.zeros((tree_rows(P), 2))
    tree_init(keys, 0, tree, P)
    _consistent(tree, P, keys)
    for step in range(3000):
        o = int(rng.integers(n))
        key = round(float(rng.random()), 1) if step % 5 else -1.0  # some walks to the root
        if step % 11 == 0:
            key = np.inf
        keys[o, 0] = key
        tree_update(tree, o, key)
        root, t = tree_root(tree)
        best = keys[:n, 0].min()
        assert t == best
        assert root == int(np.flatnonzero(keys[:n, 0] == best)[0])
    _consistent(tree, P, keys)
