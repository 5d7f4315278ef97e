"""The text of a channels CSV file: a header, then one row of ``%.10g`` numbers per sample.

:func:`csv_bytes` is what :mod:`pinneck.io.results` writes. Its rows come from the compiled
core's ``format_rows`` (``std::to_chars``, the characters of printf's ``%.10g``, the GIL
released) when the core is built, else from :func:`format_rows_python`, the twin that
defines them (Python's ``%`` operator, one format per row); ``tests/test_csvformat.py``
holds the two to the same bytes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

#: Significant digits of every number (``%.10g``).
PRECISION = 10



def format_rows_python(body: np.ndarray) -> bytes:
    """The rows of ``body``, shape (rows, columns), as text.

    ``%.10g`` joined by commas, each row ended by a newline (Python's spelling of nan and
    inf).
    """
    row = ",".join([f"%.{PRECISION}g"] * body.shape[1])  # one % per row: 2x a format per value
    return "".join([row % tuple(values) + "\n" for values in body.tolist()]).encode("ascii")


def compiled_formatter() -> Any:
    """The compiled core's ``format_rows(values, precision)``.

    None when the core is not built (or is a build from before it).
    """
    from pinneck.physics.core import extension_attribute

    return extension_attribute("format_rows")


def format_rows(body: np.ndarray) -> bytes:
    """The rows of ``body`` as :func:`format_rows_python` writes them, compiled if possible."""
    fmt = compiled_formatter()
    if fmt is None or body.size == 0:
        return format_rows_python(body)
    return bytes(fmt(np.ascontiguousarray(body, dtype=np.float64), PRECISION))


def csv_bytes(names: Sequence[str], columns: Sequence[np.ndarray]) -> bytes:
    """A CSV file: the header ``names`` then the columns side by side, one row per sample.

    Args:
        names: Column names (``time_s`` first, by the results folder's convention).
        columns: One array per name, all of one length.
    """
    body = np.column_stack(list(columns))
    return (",".join(names) + "\n").encode("utf-8") + format_rows(body)
