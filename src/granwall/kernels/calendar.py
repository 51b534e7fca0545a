"""The event calendar: a complete binary (tournament) tree over particles.

Each particle owns one leaf whose key is the time of its own next event; every internal node holds
the leaf with the smallest key below it, so the root is the next event of the whole cell. Changing
one key costs one walk to the root (log2 of the number of leaves), cut short as soon as a node is
unchanged. Each node stores its winner's key beside its id (``tree[k] = (key, id)``), so a walk
reads one cache line per level: reading the keys from the particles' records instead cost a cache
miss per level and made a collision 3.4x dearer at N = 256,000 than at 4,000. Stale events are
not removed: each carries the collision counter of its partner and is checked when it reaches the
root (lazy invalidation).
"""
from numba import njit

from .prefetch import prefetch

#: levels of a leaf's path to the root prefetched by :func:`tree_prefetch_path`: the nodes
#: below the top 2^15 (512 KiB, which stay in the L2 cache)
PATH_PREFETCH = 6


def tree_size(n_leaves: int) -> int:
    """The number of leaves P, a power of two >= n_leaves (the tree has 2 P entries)."""
    p = 1
    while p < max(n_leaves, 1):
        p *= 2
    return p


@njit(cache=True, _nrt=False, error_model="numpy")
def tree_init(keys, col, tree, P):
    """Fill ``tree`` (2 P, 2) float64 from the keys ``keys[:, col]`` (padding leaves must hold
    inf). The keys come as a 2-D array and a column, not as a view: a view costs an atomic
    reference count at every call."""
    for o in range(P):
        tree[P + o, 0] = keys[o, col]
        tree[P + o, 1] = o
    for k in range(P - 1, 0, -1):
        a = 2 * k if tree[2 * k, 0] <= tree[2 * k + 1, 0] else 2 * k + 1
        tree[k, 0] = tree[a, 0]
        tree[k, 1] = tree[a, 1]


@njit(cache=True, _nrt=False, error_model="numpy")
def tree_update(tree, P, o, key):
    """Set the key of leaf o and restore the tree above it.

    Each level plays the node on the path (its winner and key held in registers) against its
    sibling; on equal keys the left one wins, so the root is the smallest index among the
    smallest keys. Reading the pair back from the node just written instead cost 1.5x per walk
    (a store-to-load round trip on every level; 100 against 67 ns for a walk of 12 levels).
    """
    k = P + o
    tree[k, 0] = key
    wid = float(o)
    while k > 1:
        s = k ^ 1  # the sibling
        ks = tree[s, 0]
        if (ks < key) | ((s < k) & (ks == key)):
            key = ks
            wid = tree[s, 1]
        k >>= 1
        if tree[k, 0] == key and tree[k, 1] == wid:
            break  # this node is unchanged, hence every node above it
        tree[k, 0] = key
        tree[k, 1] = wid


@njit(cache=True, _nrt=False, error_model="numpy")
def tree_root(tree):
    """The leaf with the smallest key, and that key."""
    return int(tree[1, 1]), tree[1, 0]


@njit(cache=True, _nrt=False, error_model="numpy", inline="always")
def tree_prefetch_path(tree, P, o):
    """Put the lowest PATH_PREFETCH nodes of leaf o's path in flight, ahead of an update
    (the walk itself reads them one level after the other)."""
    k = P + o
    for _ in range(PATH_PREFETCH):
        if k < 2**15:
            break
        prefetch(tree, k)
        k >>= 1
