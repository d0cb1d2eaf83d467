"""Plain CSV files for the shipped matrices, readable from C++ as well as numpy.

Format: one header line ``<corner>,<column name>,...``, then one line per row
``<row name>,<value>,...``; no quoting (names hold no commas), no comments. Values are
written with a fixed format so a rebuild is byte-identical.
"""
from __future__ import annotations

import os
from typing import List, Sequence

import numpy as np


class KbFileError(ValueError):
    """A shipped matrix file that does not match the vocabularies."""


def write_matrix(path: str, corner: str, row_names: Sequence[str],
                 column_names: Sequence[str], values: np.ndarray, fmt: str) -> None:
    values = np.asarray(values, dtype=float)
    if values.shape != (len(row_names), len(column_names)):
        raise ValueError("matrix %s: shape %s does not match %d x %d names"
                         % (path, values.shape, len(row_names), len(column_names)))
    lines = [",".join([corner] + list(column_names))]
    for name, row in zip(row_names, values):
        lines.append(",".join([name] + [fmt % v for v in row]))
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    with open(path, "w", encoding="utf-8", newline="\n") as handle:
        handle.write("\n".join(lines) + "\n")


def read_matrix(path: str, corner: str, row_names: Sequence[str],
                column_names: Sequence[str]) -> np.ndarray:
    """Read a matrix and check its header and row names against the vocabularies."""
    try:
        with open(path, encoding="utf-8") as handle:
            lines = [line.rstrip("\n") for line in handle if line.strip()]
    except OSError as err:
        raise KbFileError("cannot read %s: %s" % (path, err)) from err
    if not lines:
        raise KbFileError("%s: empty file" % path)
    header = lines[0].split(",")
    expected = [corner] + list(column_names)
    if header != expected:
        raise KbFileError("%s: header does not match the vocabulary: expected %r..., got "
                          "%r..." % (path, expected[:4], header[:4]))
    if len(lines) - 1 != len(row_names):
        raise KbFileError("%s: expected %d rows, got %d"
                          % (path, len(row_names), len(lines) - 1))
    out = np.empty((len(row_names), len(column_names)))
    for i, (line, name) in enumerate(zip(lines[1:], row_names)):
        fields = line.split(",")
        if fields[0] != name or len(fields) != len(column_names) + 1:
            raise KbFileError("%s: line %d: expected row %r with %d values"
                              % (path, i + 2, name, len(column_names)))
        try:
            out[i] = [float(v) for v in fields[1:]]
        except ValueError as err:
            raise KbFileError("%s: line %d: %s" % (path, i + 2, err)) from err
    return out


def read_rows(path: str) -> List[List[str]]:
    """Rows of a small CSV table (header included)."""
    with open(path, encoding="utf-8") as handle:
        return [line.rstrip("\n").split(",") for line in handle if line.strip()]
