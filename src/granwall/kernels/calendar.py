"""The event calendar: a tournament tree over particles.

Each particle owns one leaf whose key is the time of its own next event; every internal node holds
the leaf with the smallest key below it, so the root is the next event of the whole cell. The
leaves come in groups of GROUP = 8, whose keys fill one cache line: an update plays its group's
8 keys out again (a knock-out of three rounds, branch-free) and then walks the binary tree over
the groups' winners to the root (log2 of the number of groups), cut short as soon as a node is
unchanged. Each node stores its winner's key beside its id (``tree[k] = (key, id)``), so a walk
reads one cache line per level: reading the keys from the particles' records instead cost a cache
miss per level and made a collision 3.4x dearer at N = 256,000 than at 4,000. The groups replace
the three lowest levels of a binary tree (12 bytes per leaf instead of 32), with the same root at
every step: in-process A/B medians 1.045x and 1.036x in the report's default and tall cells,
1.035x at N = 4,000, 1.004x at 262,144 (best slices 1.056x) and 1.021x at 10^6.
Stale events are not removed: each carries the collision counter of its partner and is checked
when it reaches the root (lazy invalidation).

A bucket calendar (Paul, J. Comput. Phys. 221, 615 (2007), as in Smallenburg's EDMD) was tried
in place of the tree at large N, exact as well (one stamped entry per object, lazy deletion):
0.83-0.92x of the tree at N = 262,144 and 0.88x at 32,768 over four settings of its bucket
width and ring, its inserts missing the caches as much as the tree's walks do.
"""
from numba import njit

from .prefetch import prefetch

#: leaves per group: the keys of a group fill one cache line (8 float64), and the tree above
#: plays the groups' winners
GROUP = 8
#: lines of a leaf's path to the root prefetched by :func:`tree_prefetch_path` (trees of 2^15
#: leaves and more): the group's line, then the nodes numbered 2^PATH_FROM and above
PATH_PREFETCH = 6
PATH_FROM = 12


def tree_size(n_leaves: int) -> int:
    """The number of leaves P, a power of two >= n_leaves and at least 2 GROUP."""
    p = 2 * GROUP
    while p < n_leaves:
        p *= 2
    return p


def tree_rows(P: int) -> int:
    """Rows of the (rows, 2) float64 array of a tree of P leaves: the nodes of the tree over
    the P / GROUP groups (rows 1 to 2 P / GROUP - 1, row 0 unused), then the leaves' keys, two
    to a row, so that each group's line starts on a multiple of 64 bytes."""
    return 2 * (P // GROUP) + P // 2


@njit(cache=True, _nrt=False, error_model="numpy", inline="always")
def _group_winner(tree, g, G):
    """The smallest key of group g's leaves and its leaf (the lowest index on equal keys):
    a knock-out of the 8 keys in three rounds, the left one winning ties as in the tree."""
    r = 2 * G + 4 * g  # the group's first row: leaves 8 g, 8 g + 1 in row r
    k0, k1 = tree[r, 0], tree[r, 1]
    k2, k3 = tree[r + 1, 0], tree[r + 1, 1]
    k4, k5 = tree[r + 2, 0], tree[r + 2, 1]
    k6, k7 = tree[r + 3, 0], tree[r + 3, 1]
    a = k1 < k0
    ka, ia = (k1 if a else k0), (1 if a else 0)
    b = k3 < k2
    kb, ib = (k3 if b else k2), (3 if b else 2)
    c = k5 < k4
    kc, ic = (k5 if c else k4), (5 if c else 4)
    d = k7 < k6
    kd, id_ = (k7 if d else k6), (7 if d else 6)
    e = kb < ka
    ke, ie = (kb if e else ka), (ib if e else ia)
    f = kd < kc
    kf, if_ = (kd if f else kc), (id_ if f else ic)
    h = kf < ke
    return (kf if h else ke), float(GROUP * g + (if_ if h else ie))


@njit(cache=True, _nrt=False, error_model="numpy")
def tree_init(keys, col, tree, P):
    """Fill ``tree`` (tree_rows(P), 2) float64 from the keys ``keys[:, col]`` (padding leaves
    must hold inf). The keys come as a 2-D array and a column, not as a view: a view costs an
    atomic reference count at every call."""
    G = P // GROUP
    for o in range(P):
        tree[2 * G + o // 2, o % 2] = keys[o, col]
    for g in range(G):
        tree[G + g, 0], tree[G + g, 1] = _group_winner(tree, g, G)
    for k in range(G - 1, 0, -1):
        a = 2 * k if tree[2 * k, 0] <= tree[2 * k + 1, 0] else 2 * k + 1
        tree[k, 0] = tree[a, 0]
        tree[k, 1] = tree[a, 1]


@njit(cache=True, _nrt=False, error_model="numpy")
def tree_update(tree, P, o, key):
    """Set the key of leaf o and restore the tree above it.

    The group's winner is played out again from its line of 8 keys; then each level plays the
    node on the path (its winner and key held in registers) against its sibling; on equal keys
    the left one wins, so the root is the smallest index among the smallest keys. Reading the
    pair back from the node just written instead cost 1.5x per walk (a store-to-load round trip
    on every level; 100 against 67 ns for a walk of 12 levels).
    """
    G = P // GROUP
    g = o // GROUP
    tree[2 * G + o // 2, o % 2] = key
    key, wid = _group_winner(tree, g, G)
    k = G + g
    if tree[k, 0] == key and tree[k, 1] == wid:
        return  # the group's winner is unchanged, hence every node above it
    tree[k, 0] = key
    tree[k, 1] = wid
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
    """Put leaf o's group line and the lowest nodes of its path in flight, ahead of an update
    (the walk itself reads them one level after the other)."""
    if P < 2**15:
        return  # as before the groups: the levels of 2^15 nodes and more
    G = P // GROUP
    prefetch(tree, 2 * G + o // 2)
    k = G + o // GROUP
    for _ in range(PATH_PREFETCH - 1):
        if k < 2**PATH_FROM:
            break
        prefetch(tree, k)
        k >>= 1
