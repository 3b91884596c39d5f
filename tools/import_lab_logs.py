#!/usr/bin/python3
"""The lab's public pool logs to the CSV that tacksim reads.

The testbed's lab published its 2019 pool logs as Excel workbooks (MaDaO009/Sailboats-Position-
Keeping on GitHub, Experiment/data/*.xlsx and HostControl/*.xlsx), written by its host program
(data_writer.py) with a header row (Time, rudder, sail, x, y, roll, Heading Angle, ...) and notes
in a few cells beside it. This writes, for each workbook, OUT/PREFIX<name>.csv with the columns
t,x,y,yaw,roll,rudder,sail (the lab's Time, x, y, Heading Angle, roll, rudder, sail, unchanged),
dropping only the rows in which all seven are zero (frames the host logged before it had data).
Numbers are written as Python prints them (shortest round-trip form), lines end in CRLF: the
files are then byte for byte those tacksim's own checks were made on.

    /usr/bin/python3 tools/import_lab_logs.py WORKBOOK.xlsx... --out DIR [--prefix pool-2019-]

Reads with openpyxl (Debian's python3-openpyxl). Exits 2 with one line naming the file, row and
column on input it cannot take, having written nothing; a file already at an output path is
replaced only if it is a regular file, and each CSV appears whole or not at all.
"""

import argparse
import math
import os
import stat
import sys
import tempfile

# tacksim's column: the lab's header.
COLUMNS = [("t", "Time"), ("x", "x"), ("y", "y"), ("yaw", "Heading Angle"), ("roll", "roll"),
           ("rudder", "rudder"), ("sail", "sail")]


class BadInput(Exception):
    pass


def shown(v, most=40):
    s = str(v).replace("\n", "?")
    return repr(s if len(s) <= most else s[:most] + "...")


def rows_of(path):
    """The CSV rows of one workbook and the count of all-zero rows dropped."""
    try:
        import openpyxl
    except ImportError:
        raise BadInput("needs openpyxl: apt-get install python3-openpyxl")
    if not os.path.isfile(path):  # nor a FIFO or a device, which would block or never end
        raise BadInput(f"{path}: no such file, or not a regular file")
    try:
        book = openpyxl.load_workbook(path, read_only=True, data_only=True)
    except Exception as e:  # openpyxl raises many kinds on a file that is no workbook
        raise BadInput(f"{path}: not an Excel workbook ({type(e).__name__})")
    try:
        sheet = book.worksheets[0]
        it = sheet.iter_rows(values_only=True)
        header, line = None, 0
        for cells in it:
            line += 1
            names = [c.strip() if isinstance(c, str) else c for c in cells]
            if "Time" in names and "x" in names and "y" in names:
                header = names
                break
        if header is None:
            raise BadInput(f"{path}: no header row with Time, x and y (the lab's data_writer.py layout)")
        index = {}
        for col, name in COLUMNS:
            if name not in header:
                raise BadInput(f"{path}: row {line}: no column {name!r} (for {col})")
            index[col] = header.index(name)
        out, zeros = [], 0
        for cells in it:
            line += 1
            values = [cells[index[c]] if index[c] < len(cells) else None for c, _ in COLUMNS]
            if all(v is None or v == "" for v in values):
                continue  # a blank row (the sheet's end)
            row = []
            for (col, name), v in zip(COLUMNS, values):
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                    raise BadInput(f"{path}: row {line}: column {name!r}: not a number: {shown(v)}")
                row.append(float(v))
            if all(v == 0.0 for v in row):
                zeros += 1
                continue
            out.append(row)
        if not out:
            raise BadInput(f"{path}: no rows of data")
        return out, zeros
    finally:
        book.close()


def write_csv(path, rows):
    """The CSV at `path`, whole or not at all; only a regular file is replaced."""
    try:
        st = os.lstat(path)
        if not stat.S_ISREG(st.st_mode):
            raise BadInput(f"{path}: exists and is not a regular file; not replaced")
    except FileNotFoundError:
        pass
    folder = os.path.dirname(path) or "."
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".tmp", dir=folder)
    try:
        # CRLF line ends, as the CSV module writes them (and ../shared/real-logs has them)
        with os.fdopen(fd, "w", newline="") as f:
            f.write(",".join(c for c, _ in COLUMNS) + "\r\n")
            for r in rows:
                f.write(",".join(repr(v) for v in r) + "\r\n")
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                epilog="e.g. tools/import_lab_logs.py spk/Experiment/data/0712*.xlsx --out real-logs")
    p.add_argument("workbooks", nargs="+", help="the lab's .xlsx logs")
    p.add_argument("--out", required=True, help="folder for the CSVs (made if missing)")
    p.add_argument("--prefix", default="pool-2019-", help="put before each workbook's name (default pool-2019-)")
    a = p.parse_args()
    try:
        if os.sep in a.prefix or a.prefix in (".", ".."):
            raise BadInput(f"--prefix {shown(a.prefix)}: not part of a file name")
        names = {}
        for w in a.workbooks:
            name = a.prefix + os.path.splitext(os.path.basename(w))[0] + ".csv"
            if name in names:
                raise BadInput(f"{w}: would be written to {name} as {names[name]} is")
            names[name] = w
        # every workbook read before anything is written: a bad one leaves nothing.
        read = [(w, name) + rows_of(w) for name, w in names.items()]
        if os.path.exists(a.out) and not os.path.isdir(a.out):
            raise BadInput(f"--out {a.out}: not a folder")
        os.makedirs(a.out, exist_ok=True)
        for w, name, rows, zeros in read:
            target = os.path.join(a.out, name)
            write_csv(target, rows)
            print(f"{target}: {len(rows)} rows from {w} ({zeros} all-zero rows dropped)")
    except BadInput as e:
        print(f"import_lab_logs: {e}", file=sys.stderr)
        sys.exit(2)
    except OSError as e:
        print(f"import_lab_logs: {e.filename}: {e.strerror}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
