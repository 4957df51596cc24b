#!/usr/bin/env python3
"""check_csv_lines.py FILE...: every line of each CSV file is complete: it ends in a newline and has as many
fields as the header. Prints the row count of each file; exits 1 naming the first bad line."""
import sys

for path in sys.argv[1:]:
    data = open(path, "rb").read()
    if not data:
        sys.exit(f"{path}: empty")
    if not data.endswith(b"\n"):
        sys.exit(f"{path}: the last line is incomplete (no newline): {data.splitlines()[-1][:80]!r}")
    lines = data.decode().split("\n")[:-1]
    n = lines[0].count(",")
    for i, line in enumerate(lines[1:], start=2):
        if line.count(",") != n:
            sys.exit(f"{path} line {i}: {line.count(',') + 1} fields, the header {n + 1}: {line[:80]!r}")
    print(f"{path}: {len(lines) - 1} complete rows")
