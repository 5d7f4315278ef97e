"""The pulse-table CSV reader without pandas: pandas' cells, clean errors naming the line."""

from __future__ import annotations

import io
import math
from pathlib import Path

import pandas as pd
import pytest

from pinneck.checks.csvtable import read_csv_table
from pinneck.exceptions import InputError

BUNDLED = Path(__file__).parents[1] / "src" / "pinneck" / "data" / "nbdl" / "subject-1635.csv"


def _same(a: object, b: object) -> bool:
    if isinstance(a, float) and isinstance(b, float):
        return (math.isnan(a) and math.isnan(b)) or a == b
    return a == b


@pytest.mark.parametrize("text", [
    BUNDLED.read_text(),
    "a,b,c\n1,2\n3,4,5\n",              # a short row: NaN
    "a,b\n\n1,2\n\n3,4\n",              # blank lines skipped
    "a , b\n 1,  2\n3 ,4\n",            # spaces after commas, names stripped
    "a,b\nNA,2\n,4\nnan,null\n",        # pandas' missing-value words
    "a,a,\n1,2,3\n",                    # duplicate and empty names
    'a,b\n"1",2\n"3,5",4\n',            # quoted cells
    "a,b\n",                            # header only
    "a,b\r\n1,2\r\n3,4\r\n",            # CRLF
])
def test_cells_as_pandas_reads_them(tmp_path: Path, text: str) -> None:
    """Columns and every cell as ``pandas.read_csv(dtype=str, skipinitialspace=True)``."""
    path = tmp_path / "t.csv"
    path.write_text(text)
    table = read_csv_table(path)
    frame = pd.read_csv(io.StringIO(text), dtype=str, skipinitialspace=True)
    assert table.columns == [str(c).strip() for c in frame.columns]
    assert len(table) == len(frame)
    for ours, theirs in zip(table.columns, frame.columns, strict=True):
        assert all(_same(x, y) for x, y in zip(table[ours], frame[theirs], strict=True))


def test_row_lines_count_blank_lines(tmp_path: Path) -> None:
    path = tmp_path / "t.csv"
    path.write_text("a,b\n\n1,2\n\n3,4\n")
    assert read_csv_table(path).lines == [3, 5]


@pytest.mark.parametrize(("text", "line", "why"), [
    ("a,b\n1,2\n3,4,5\n", 3, "Expected 2 fields in line 3, saw 3"),
    ('a,b\n1,2\n"3,4\n5,6\n', 3, "EOF inside string starting at line 3"),
])
def test_unreadable_rows_name_the_line(tmp_path: Path, text: str, line: int, why: str) -> None:
    path = tmp_path / "t.csv"
    path.write_text(text)
    with pytest.raises(InputError) as info:
        read_csv_table(path)
    assert str(info.value) == (f"{path}: line {line}: found 'unreadable CSV'; allowed: a CSV "
                               "file with a header row and the same number of fields on every "
                               f"line (Error tokenizing data. C error: {why})"
                               if "Expected" in why else
                               f"{path}: line {line}: found 'unreadable CSV'; allowed: a CSV "
                               "file with a header row and the same number of fields on every "
                               f"line ({why})")


@pytest.mark.parametrize("text", ["", "  \n\n", '""\n'])
def test_empty_files(tmp_path: Path, text: str) -> None:
    path = tmp_path / "t.csv"
    path.write_text(text)
    with pytest.raises(InputError, match="an empty file"):
        read_csv_table(path)
