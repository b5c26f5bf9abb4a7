"""What the figure scripts share: the one-line error and exit 2, and reading a CSV file whose
first row is a header (log.csv, the identification log, losses CSV)."""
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
