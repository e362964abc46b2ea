"""How the Exudyn adapter lays the body's coordinates out on nodes.

Exudyn differentiates a connector on a coordinate marker over all the coordinates of the marker's node, so
the body is one node per block of coordinates: every guide-contact coordinate begins a block, and a
constraint row (whose marker is one node's coordinates) never spans two.
"""

from types import SimpleNamespace

import numpy as np

from exu_synchro.solvers.exudyn_adapter.items import block_of, body_blocks


def test_the_body_blocks_start_at_every_contact_and_keep_each_constraint_row_whole():
    """A block per guide-contact coordinate, unless a constraint row spans it; no row split."""
    rows = {"tie": [0, 0, 0, 0, 0, 0, 0, 0, 1, -1], "spans": [0, 0, 0, 0, 1, 0, 1, 0, 0, 0]}
    model = SimpleNamespace(
        size=10,
        contacts=[SimpleNamespace(coordinates=(2, 4, 6))],
        constraints={name: SimpleNamespace(row=row) for name, row in rows.items()},
    )
    blocks = body_blocks(model)
    # contacts 2 and 4 begin blocks; 6 lies inside the span of "spans" (4..6), so its block begins at 4
    assert blocks == [(0, 2), (2, 4), (4, 10)]
    for row in rows.values():
        start, stop = blocks[block_of(blocks, np.asarray(row, dtype=float))]
        assert all(start <= i < stop for i in np.flatnonzero(row))
