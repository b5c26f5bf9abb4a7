"""What the figure scripts share: the one-line error and exit 2, and reading a CSV file whose
first row is a header (log.csv, the identification log, losses CSV), whole or as named numeric
columns."""
import csv
import sys


def fail(msg):
    print(f"error: {msg}", file=sys.stderr)
    sys.exit(2)


def read_rows(path):
    """Every row of the CSV file `path`, the header first; a one-line error if it cannot be read
    or is empty."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not rows:
        fail(f"{path}: expected a header row, got an empty file")
    return rows


def read_columns(path, need):
    """The columns `need` of the CSV file `path` as lists of floats, {name: [values]}; a
    one-line error for a missing column, a short row, a value that is not a number or no data."""
    rows = read_rows(path)
    header = rows[0]
    missing = [c for c in need if c not in header]
    if missing:
        fail(f"{path}: header: expected the columns {', '.join(missing)}, got a header without them")
    idx = {c: header.index(c) for c in need}
    cols = {c: [] for c in need}
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            fail(f"{path}: line {n}: expected {len(header)} values, got {len(row)}")
        for c in need:
            try:
                cols[c].append(float(row[idx[c]]))
            except ValueError:
                fail(f"{path}: line {n}: {c}: expected a number, got '{row[idx[c]]}'")
    if not cols[need[0]]:
        fail(f"{path}: expected at least one data row, got none")
    return cols
