"""A small CSV reader for input tables (pulse files): text cells by column, no pandas.

pandas costs 0.3-0.7 s to import, a tenth of ``pinneck run``, to read a few hundred rows.
:func:`read_csv_table` reads a UTF-8 CSV file with a header row the way the tables were read
with ``pandas.read_csv(dtype=str, skipinitialspace=True)``: blank lines are skipped, spaces
after a comma dropped, quoted cells unquoted, column names stripped (duplicates numbered
``name.1``, empty ones ``Unnamed: k``), an empty cell or one of pandas' default missing-value
words (``NA``, ``nan``, ``null``...) is NaN, a short row is padded with NaN, and a row with more
cells than the header is refused naming its line.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterator
from pathlib import Path

from pinneck.checks.files import decode
from pinneck.exceptions import InputError

#: Cells pandas reads as missing by default (``pandas.read_csv``'s ``na_values``).
MISSING = frozenset({"", "#N/A", "#N/A N/A", "#NA", "-1.#IND", "-1.#QNAN", "-NaN", "-nan",
                     "1.#IND", "1.#QNAN", "<NA>", "N/A", "NA", "NULL", "NaN", "None", "n/a",
                     "nan", "null"})


class CsvTable:
    """The cells of a CSV file by column (text, or NaN where missing).

    Attributes:
        columns: The column names, in file order.
        lines: The 1-based file line of each row.
    """

    def __init__(self, columns: list[str], rows: list[list[str | float]],
                 lines: list[int]) -> None:
        self.columns = columns
        self.lines = lines
        self._cells = {name: [row[k] for row in rows] for k, name in enumerate(columns)}

    def __len__(self) -> int:
        return len(self.lines)

    def __getitem__(self, column: str) -> list[str | float]:
        return self._cells[column]

    def __iter__(self) -> Iterator[str]:
        return iter(self.columns)


def _names(header: list[str]) -> list[str]:
    out: list[str] = []
    seen: dict[str, int] = {}
    for k, raw in enumerate(header):
        name = raw.strip() or f"Unnamed: {k}"
        if name in seen:
            seen[name] += 1
            name = f"{name}.{seen[name]}"
        else:
            seen[name] = 0
        out.append(name)
    return out


def read_csv_table(path: Path) -> CsvTable:
    """The cells of a UTF-8 CSV file with a header row (see the module text).

    Raises:
        InputError: Not readable, not UTF-8, empty, or not parsable as CSV (with the line).
    """
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise InputError(path, None, str(path), f"a readable CSV file ({exc.strerror})") from None
    text = decode(raw, path)
    if not text.strip():
        raise InputError(path, None, "an empty file", "a CSV file with a header row", line=1)
    reader = csv.reader(io.StringIO(text, newline=""), skipinitialspace=True, strict=True)
    header: list[str] | None = None
    rows: list[list[str | float]] = []
    lines: list[int] = []
    start = 1  # the line the record being read starts on
    try:
        for fields in reader:
            line, start = start, reader.line_num + 1
            if not fields or (len(fields) == 1 and not fields[0].strip()):
                continue  # a blank line
            if header is None:
                header = _names(fields)
                continue
            if len(fields) > len(header):
                raise _unreadable(path, f"Error tokenizing data. C error: Expected "
                                  f"{len(header)} fields in line {line}, saw {len(fields)}",
                                  line)
            cells: list[str | float] = [float("nan") if f in MISSING else f for f in fields]
            rows.append(cells + [float("nan")] * (len(header) - len(cells)))
            lines.append(line)
    except csv.Error as exc:  # an unclosed quote, a NUL character...
        what = "EOF inside string" if "end of data" in str(exc) else str(exc)
        raise _unreadable(path, f"{what} starting at line {start}", start) from None
    if header is None:  # only blank cells, e.g. '""'
        raise InputError(path, None, "an empty file", "a CSV file with a header row", line=1)
    return CsvTable(header, rows, lines)


def _unreadable(path: Path, first: str, line: int | None) -> InputError:
    return InputError(path, None, "unreadable CSV", f"a CSV file with a header row and the "
                      f"same number of fields on every line ({first})", line=line)
