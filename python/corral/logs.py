"""corral's MCAP logs as arrays: robot states, contacts, events and metrics."""

from __future__ import annotations

from typing import Optional

import numpy as np

from corral._corral import read_log_columns


def read_log(path, frames: Optional[bool] = None):
    """The log at ``path`` as ``{"robot_states", "contacts", "events", "metrics"}``,
    decoded in Rust with the schemas the log embeds.

    Each table is a pandas ``DataFrame`` when pandas is installed (or
    ``frames=True``), else a dict of numpy arrays (text columns as arrays of
    str). ``robot_states`` has one row per robot per logged frame
    (``time_s``, ``id``, positions in cm, heading in rad, ...), ``contacts``
    one per contact (as ``corral contacts`` writes them), ``events`` one per
    event (``time_s``, ``level``, ``name``, ``message``), ``metrics`` one per
    frame (a metric without a value, such as a formation error with no
    formation, is NaN).
    """
    columns = read_log_columns(str(path))
    tables = {
        name: {key: np.asarray(value) for key, value in table.items()}
        for name, table in columns.items()
    }
    if frames is False:
        return tables
    try:
        import pandas as pd
    except ImportError:
        if frames:
            raise
        return tables
    return {name: pd.DataFrame(table) for name, table in tables.items()}
