"""tools/import_lab_logs.py: the lab's workbooks to the CSV the docs use (issue 32)."""

import csv
import datetime
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

openpyxl = pytest.importorskip("openpyxl")

SOURCE = Path(os.environ.get("TACKSIM_SOURCE_DIR", Path(__file__).resolve().parents[2]))
TOOL = SOURCE / "tools" / "import_lab_logs.py"
REAL = SOURCE.parent / "shared" / "real-logs"

# the host program's header row (data_writer.py, July 2019), and its notes beside the data.
HEADER = ["Time", "rudder", "sail", "x", "y", "roll", "Heading Angle", "desired yaw", "desired roll", "v", "u", "p",
          "w", "Current (mA)", "Voltage (v)", "Power (mW)", "Keeping State", "tacking angle", None, "Start Time"]


def workbook(path, rows, header=HEADER):
    """A workbook laid out as the lab's: header, notes in T2:T4, then the rows (t,x,y,yaw,roll,rudder,sail)."""
    book = openpyxl.Workbook()
    sheet = book.active
    sheet.append(header)
    for k, r in enumerate(rows):
        t, x, y, yaw, roll, rudder, sail = r
        line = [t, rudder, sail, x, y, roll, yaw, 1.57, 0, 0.1, 0.0, 0.0, 0.0, 120, 7.4, 888, 1, 0.7]
        if k < 3:  # the notes the host writes beside the first rows
            line += [None, ["Thu Jul 11 11:02:00 2019", "target:[3,6]", "dM:1.8,dT:1"][k]]
        sheet.append(line)
    book.save(path)


def run(*args):
    return subprocess.run([sys.executable, str(TOOL), *map(str, args)], capture_output=True, text=True)


def test_the_seven_columns_come_out_unchanged_and_only_all_zero_rows_go(tmp_path):
    rows = [(0, 0, 0, 0, 0, 0, 0),  # before the host had data
            (0.9, 1.375967889628579e-05, -3.169252065864656e-05, 0.0, 0.0, -0.36, 1.24),
            (1.0, 3.380213563321654, 1.479904164433448, 1.15, 0.0, -0.37, 1.24),
            (1.1, 3.38, 1.48, 1.16, -0.05, 0.785, 0.3),
            (1.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)]  # a zero pose at a time is not all zero
    workbook(tmp_path / "07121102.xlsx", rows)
    p = run(tmp_path / "07121102.xlsx", "--out", tmp_path / "logs")
    assert p.returncode == 0, p.stderr
    out = tmp_path / "logs" / "pool-2019-07121102.csv"
    assert p.stdout == f"{out}: 4 rows from {tmp_path / '07121102.xlsx'} (1 all-zero rows dropped)\n"
    assert out.read_bytes() == (b"t,x,y,yaw,roll,rudder,sail\r\n"
                                b"0.9,1.375967889628579e-05,-3.169252065864656e-05,0.0,0.0,-0.36,1.24\r\n"
                                b"1.0,3.380213563321654,1.479904164433448,1.15,0.0,-0.37,1.24\r\n"
                                b"1.1,3.38,1.48,1.16,-0.05,0.785,0.3\r\n"
                                b"1.2,0.0,0.0,0.0,0.0,0.0,0.0\r\n")
    assert [f.name for f in (tmp_path / "logs").iterdir()] == ["pool-2019-07121102.csv"]  # no temporary left


@pytest.mark.skipif(not REAL.is_dir(), reason="no ../shared/real-logs here")
def test_every_real_log_put_in_the_labs_layout_comes_back_byte_for_byte(tmp_path):
    sources = sorted(REAL.glob("pool-2019-*.csv"))
    assert sources
    books = []
    for src in sources:
        with open(src) as f:
            rows = [tuple(float(v) for v in r) for r in list(csv.reader(f))[1:]]
        # an all-zero frame first, as the host logs it; the columns in the workbook's order.
        books.append(tmp_path / (src.stem[len("pool-2019-"):] + ".xlsx"))
        workbook(books[-1], [(0,) * 7] + rows)
    p = run(*books, "--out", tmp_path / "out")
    assert p.returncode == 0, p.stderr
    for src in sources:
        assert (tmp_path / "out" / src.name).read_bytes() == src.read_bytes(), src.name


def one_line_refusal(p, text):
    assert p.returncode == 2, p.stdout + p.stderr
    assert text in p.stderr
    assert p.stderr.count("\n") == 1, p.stderr


def test_bad_workbooks_are_refused_in_one_line_and_nothing_is_written(tmp_path):
    good = tmp_path / "good.xlsx"
    workbook(good, [(0.1, 1, 2, 0.5, 0.0, 0.1, 1.0)])
    (tmp_path / "text.xlsx").write_text("t,x,y\n")
    one_line_refusal(run(good, tmp_path / "text.xlsx", "--out", tmp_path / "o"), "text.xlsx: not an Excel workbook")
    no_heading = tmp_path / "no_heading.xlsx"
    workbook(no_heading, [(0.1, 1, 2, 0.5, 0.0, 0.1, 1.0)], header=[h if h != "Heading Angle" else "heading" for h in HEADER])
    one_line_refusal(run(good, no_heading, "--out", tmp_path / "o"), "no column 'Heading Angle' (for yaw)")
    bad_x = tmp_path / "bad_x.xlsx"
    workbook(bad_x, [(0.1, 1, 2, 0.5, 0.0, 0.1, 1.0), (0.2, "root:$6$" + "x" * 200, 2, 0.5, 0.0, 0.1, 1.0)])
    p = run(good, bad_x, "--out", tmp_path / "o")
    one_line_refusal(p, "bad_x.xlsx: row 3: column 'x': not a number: 'root:$6$xxxx")
    assert len(p.stderr) < 200  # a cell is quoted cut short
    no_header = tmp_path / "no_header.xlsx"
    workbook(no_header, [(0.1, 1, 2, 0.5, 0.0, 0.1, 1.0)], header=["a", "b"])
    one_line_refusal(run(no_header, "--out", tmp_path / "o"), "no header row with Time, x and y")
    one_line_refusal(run(good, tmp_path / "missing.xlsx", "--out", tmp_path / "o"), "missing.xlsx: no such file")
    os.mkfifo(tmp_path / "fifo.xlsx")
    one_line_refusal(run(good, tmp_path / "fifo.xlsx", "--out", tmp_path / "o"), "fifo.xlsx: no such file, or not a regular file")
    # the good workbook came first each time: still nothing of it was written.
    assert not (tmp_path / "o").exists()
    one_line_refusal(run(good, tmp_path / "sub" / "good.xlsx", "--out", tmp_path / "o"), "would be written to pool-2019-good.csv")


def test_an_output_that_is_a_fifo_is_left_as_it_is(tmp_path):
    good = tmp_path / "good.xlsx"
    workbook(good, [(0.1, 1, 2, 0.5, 0.0, 0.1, 1.0)])
    os.mkfifo(tmp_path / "pool-2019-good.csv")
    one_line_refusal(run(good, "--out", tmp_path), "is not a regular file; not replaced")
    assert stat.S_ISFIFO(os.lstat(tmp_path / "pool-2019-good.csv").st_mode)
    # a regular file there is replaced whole.
    os.unlink(tmp_path / "pool-2019-good.csv")
    (tmp_path / "pool-2019-good.csv").write_text("old\n")
    assert run(good, "--out", tmp_path).returncode == 0
    assert (tmp_path / "pool-2019-good.csv").read_bytes() == b"t,x,y,yaw,roll,rudder,sail\r\n0.1,1.0,2.0,0.5,0.0,0.1,1.0\r\n"
