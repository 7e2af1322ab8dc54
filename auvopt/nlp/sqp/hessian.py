"""Convexification of the Lagrangian Hessian that keeps its sparsity pattern fixed.

The variables fall into the connected components of the Hessian's sparsity graph (in
multiple shooting: one small block per stage). Each small component is a dense block of
the QP's ``P``, made positive definite every iteration by clipping its eigenvalues (all
blocks of one size in one batched ``eigh``); a large component keeps the Hessian's own
pattern and is shifted along its diagonal by a Gershgorin bound, so ``P`` stays sparse.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from auvopt.nlp.sqp.functions import Pattern

__all__ = ["MAX_DENSE", "Convexifier", "components"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: the largest component made a dense block (larger: a diagonal shift)
MAX_DENSE = 60


def components(n: int, rows: IntArray, cols: IntArray) -> IntArray:
    """The connected component of each of ``n`` vertices of the graph with edges
    ``rows[k] -- cols[k]``, labelled by its smallest vertex (label propagation with
    pointer jumping: a union-find in numpy)."""
    label = np.arange(n, dtype=np.int64)
    while True:
        low = np.minimum(label[rows], label[cols])
        new = label.copy()
        np.minimum.at(new, rows, low)
        np.minimum.at(new, cols, low)
        new = new[new]  # pointer jumping: follow each label to its own label
        if np.array_equal(new, label):
            return label
        label = new


class _Group:
    """The dense blocks of one size: their variables and where their entries go."""

    def __init__(self, blocks: IntArray) -> None:
        self.vars = blocks  # (n_blocks, size), ascending within a block
        size = blocks.shape[1]
        self.iu, self.ju = np.triu_indices(size)
        self.pos = np.zeros(0, dtype=np.int64)  # P positions of (block, iu, ju), set later
        self.h_pos = np.zeros(0, dtype=np.int64)  # Hessian nonzeros of these blocks
        self.h_blk = np.zeros(0, dtype=np.int64)
        self.h_i = np.zeros(0, dtype=np.int64)
        self.h_j = np.zeros(0, dtype=np.int64)


class Convexifier:
    """A positive definite ``P`` (upper triangle, fixed CSC pattern) from the Hessian's
    upper-triangle nonzeros (``__call__``).

    Parameters
    ----------
    hess : Pattern
        The upper-triangle pattern of the Lagrangian Hessian.
    floor : float
        Eigenvalues are clipped to at least ``floor * max(1, max |H|)``.
    """

    def __init__(self, hess: Pattern, floor: float = 1e-8) -> None:
        n = hess.shape[0]
        self.n, self.floor = n, floor
        label = components(n, hess.rows, hess.cols)
        roots, comp, sizes = np.unique(label, return_inverse=True, return_counts=True)
        local = np.zeros(n, dtype=np.int64)  # index of each variable within its component
        order = np.argsort(comp, kind="stable")
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        local[order] = np.arange(n) - np.repeat(starts, sizes)
        large = sizes[comp] > MAX_DENSE
        self._groups: list[_Group] = []
        entries_r: list[IntArray] = []
        entries_c: list[IntArray] = []
        for size in np.unique(sizes[sizes <= MAX_DENSE]):
            ids = np.flatnonzero(sizes == size)
            grp = _Group(order.reshape(-1)[starts[ids][:, None] + np.arange(size)])
            rank = np.full(len(roots), -1, dtype=np.int64)
            rank[ids] = np.arange(len(ids))
            sel = np.flatnonzero(rank[comp[hess.rows]] >= 0)
            grp.h_pos, grp.h_blk = sel, rank[comp[hess.rows[sel]]]
            grp.h_i, grp.h_j = local[hess.rows[sel]], local[hess.cols[sel]]
            entries_r.append(grp.vars[:, grp.iu].ravel())
            entries_c.append(grp.vars[:, grp.ju].ravel())
            self._groups.append(grp)
        # large components: the Hessian's own entries plus the whole diagonal
        sel = np.flatnonzero(large[hess.rows])
        diag = np.flatnonzero(large)
        key = np.concatenate([hess.cols[sel] * n + hess.rows[sel], diag * n + diag])
        ukey, inv = np.unique(key, return_inverse=True)
        self._large_h = sel
        self._large_rows, self._large_cols = hess.rows[sel], hess.cols[sel]
        self._large_diag, self._diag_comp = diag, comp[diag]
        self._n_comp = len(roots)
        entries_r.append(ukey % n)
        entries_c.append(ukey // n)
        rows, cols = np.concatenate(entries_r), np.concatenate(entries_c)
        csc = np.lexsort((rows, cols))
        pos = np.empty_like(csc)
        pos[csc] = np.arange(len(csc))
        start = 0
        for grp in self._groups:
            k = grp.vars.shape[0] * len(grp.iu)
            grp.pos, start = pos[start:start + k], start + k
        large_pos = pos[start:]
        self._large_h_pos = large_pos[inv[:len(sel)]]
        self._large_diag_pos = large_pos[inv[len(sel):]]
        self.indices = rows[csc]
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(cols, minlength=n))])
        self.nnz = len(rows)
        col_of = np.repeat(np.arange(n), np.diff(self.indptr))
        self.diag_pos = np.flatnonzero(self.indices == col_of)  # every diagonal is in P
        self.max_block = int(sizes.max()) if n else 0

    def __call__(self, h: FloatArray, shift: float = 0.0) -> FloatArray:
        """``P``'s nonzeros (CSC order) from the Hessian's nonzeros ``h``, plus ``shift``
        times the identity."""
        out = np.zeros(self.nnz)
        delta = self.floor * max(1.0, float(np.max(np.abs(h), initial=0.0)))
        for grp in self._groups:
            nb, size = grp.vars.shape
            blocks = np.zeros((nb, size, size))
            vals = h[grp.h_pos]
            blocks[grp.h_blk, grp.h_i, grp.h_j] = vals
            blocks[grp.h_blk, grp.h_j, grp.h_i] = vals  # symmetric: the diagonal twice, same
            lam, vec = np.linalg.eigh(blocks)
            clipped = (vec * np.maximum(lam, delta)[:, None, :]) @ vec.transpose(0, 2, 1)
            out[grp.pos] = clipped[:, grp.iu, grp.ju].ravel()
        if len(self._large_diag):
            out[self._large_h_pos] += h[self._large_h]
            out[self._large_diag_pos] += self._gershgorin(h, out, delta)
        out[self.diag_pos] += shift
        return out

    def _gershgorin(self, h: FloatArray, out: FloatArray, delta: float) -> FloatArray:
        """The diagonal shift of each large component's variables that makes its block's
        Gershgorin discs lie right of ``delta``."""
        r, c = self._large_rows, self._large_cols
        off = r != c
        radius = np.zeros(self.n)
        np.add.at(radius, r[off], np.abs(h[self._large_h][off]))
        np.add.at(radius, c[off], np.abs(h[self._large_h][off]))
        d = self._large_diag
        low = out[self._large_diag_pos] - radius[d]
        worst = np.full(self._n_comp, np.inf)
        np.minimum.at(worst, self._diag_comp, low)
        shift: FloatArray = np.maximum(0.0, delta - worst[self._diag_comp])
        return shift
