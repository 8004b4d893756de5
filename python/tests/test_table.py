"""stickslip.table against `stickslip table` with the same arguments: the CSV text byte for byte
(but for the command and the timing), every array the very number the CLI printed, dtypes and
shapes, refusals, progress, the GIL released, and Ctrl-C."""
import os
import signal
import threading
import time

import numpy as np
import pytest

import stickslip
from conftest import run_cli

KW = dict(kappa=[2 / 7, 0.75], mu=[0.5, 10], e_n=0.95, angles=np.array([1.0, 30.0, 60.0, 80.0]), contact=["pair", "wall"])
OPTIONS = ["--kappa", repr(2 / 7), "0.75", "--mu", "0.5", "10", "--en", "0.95", "--angles", "1", "30", "60", "80",
           "--contact", "pair", "wall"]
# write_table_csv's row format, column by column (collision/tables/table.cpp).
FORMATS = ["%.10g", "%.10g", "%.10g", "%s", "%s", "%.15g", "%.12g", "%.12g", "%.4g", "%.4g", "%s", "%.8g", "%.10g"]


def varying(line):
    return line.startswith("# command: ") or line.startswith("# impacts: ")


def comparable(text):
    return [line for line in text.splitlines() if not varying(line)]


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    d = tmp_path_factory.mktemp("table")
    r = run_cli(["table"] + OPTIONS + ["--out", d / "t.csv", "--boundaries", d / "b.csv"])
    assert r.exit_code == 0, r.err
    return stickslip.table(**KW), (d / "t.csv").read_text(), (d / "b.csv").read_text()


def test_the_csv_texts_are_the_clis(both):
    py, csv, boundaries = both
    assert comparable(py["csv"]) == comparable(csv)
    assert comparable(py["boundaries_csv"]) == comparable(boundaries)
    assert sum(varying(line) for line in csv.splitlines()) == 2


def test_every_array_holds_the_number_the_cli_printed(both):
    py, csv, _ = both
    lines = [line for line in csv.splitlines() if not line.startswith("#")]
    names, rows = lines[0].split(","), [line.split(",") for line in lines[1:]]
    assert list(py["columns"]) == names
    for k, (name, fmt) in enumerate(zip(names, FORMATS)):
        column = py["columns"][name]
        assert column.shape == (len(rows),)
        assert [fmt % v for v in column] == [row[k] for row in rows], name


def test_dtypes_and_shapes(both):
    py, _, _ = both
    n = len(py["columns"]["beta"])
    assert n >= 2 * 2 * 2 * 4  # every series at every angle, plus the angles refined near boundaries
    for name, column in py["columns"].items():
        assert column.shape == (n,)
        if name in ("end_rule", "contact", "regime"):
            assert column.dtype.kind == "U", name
        else:
            assert column.dtype == np.float64, name
    series = py["series"]
    assert series["kappa"].dtype == np.float64 and series["kappa"].shape == (8,)
    assert len(series["regimes"]) == 8 and all(len(r) == len(b) + 1 for r, b in zip(series["regimes"],
                                                                                   series["boundaries_deg"]))
    assert py["metadata"]["impacts"] >= n and py["metadata"]["code_version"] == stickslip.__version__
    assert py["metadata"]["command"].startswith("stickslip.table(kappa=[0.2857142857142857, 0.75]")


def test_full_precision_a_row_is_the_impact_of_its_parameters(both):
    py, _, _ = both
    c = py["columns"]
    i = int(np.flatnonzero((c["contact"] == "wall") & (c["angle_deg"] == 60.0) & (c["mu"] == 10))[0])
    j = stickslip.impact(kappa=float(c["kappa"][i]), mu=10, e_n=0.95, angle=60, contact="wall")
    assert c["beta"][i] == j["beta"] and c["e_n"][i] == j["e_n"]


def test_angle_range_and_paper_lists_as_the_cli():
    py = stickslip.table(kappa=0.75, mu=0.5, e_n=0.9, angle_range=(10, 80, 35), refine_step=0)
    assert list(py["columns"]["angle_deg"]) == [10.0, 45.0, 80.0]


@pytest.mark.parametrize("kw,options", [
    (dict(angles=[95]), ["--angles", "95"]),
    (dict(angle_range=(0, float("inf"), 1)), ["--angle-range", "0", "inf", "1"]),
    (dict(angles=[30], refine_step=1e-9), ["--angles", "30", "--refine-step", "1e-9"]),
    (dict(angles=[30], distribution="gauss"), ["--angles", "30", "--distribution", "gauss"]),
    (dict(angles=[30], contact=["pair", "ceiling"]), ["--angles", "30", "--contact", "pair", "ceiling"]),
    (dict(angles=[]), None),
])
def test_refusals_are_value_errors_in_the_clis_words(kw, options, tmp_path):
    base = dict(kappa=0.75, mu=0.5, e_n=0.9)
    with pytest.raises(ValueError) as e:
        stickslip.table(**base, **kw)
    if options is None:
        assert str(e.value) == "parameter angles = empty list is not accepted; required: at least one value"
        return
    r = run_cli(["table", "--kappa", "0.75", "--mu", "0.5", "--en", "0.9"] + options + ["--out", tmp_path / "t.csv"])
    assert r.exit_code == 2 and not (tmp_path / "t.csv").exists()
    assert str(e.value) == r.error()


def test_wrong_types_name_the_parameter():
    with pytest.raises(TypeError, match=r"^parameter angles = 'abc' is not accepted; required: a real number or"):
        stickslip.table(kappa=0.75, mu=0.5, e_n=0.9, angles="abc")
    with pytest.raises(TypeError, match=r"^parameter phases = 2.5 is not accepted; required: an integer"):
        stickslip.table(kappa=0.75, mu=0.5, e_n=0.9, angles=[30], phases=2.5)


def test_progress_counts_the_series():
    calls = []
    stickslip.table(kappa=[0.5, 0.75], mu=[0.5, 1, 2], e_n=0.9, angles=[30], progress=lambda d, t: calls.append((d, t)))
    assert calls[-1] == (6, 6)
    assert all(t == 6 and 1 <= d <= 6 for d, t in calls) and [d for d, _ in calls] == sorted(d for d, _ in calls)


def grid_of_series(n):
    return dict(kappa=list(np.linspace(0.3, 0.9, n)), mu=[0.5, 1.0], e_n=0.9, angles=np.linspace(1, 89, 45))


def test_an_exception_in_progress_stops_the_table():
    calls = []

    def stop(done, total):
        calls.append(done)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        stickslip.table(**grid_of_series(8), progress=stop)
    assert len(calls) == 1


def test_ctrl_c_stops_the_table():
    # SIGINT while the main thread is inside the computation (as the terminal sends it on Ctrl-C):
    # Python's handler only notes it; the table checks for it after each series. 2000 series take
    # seconds even on an idle machine (120 finished within the 0.3 s there), so the signal always
    # arrives inside the computation.
    calls = []
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            stickslip.table(**grid_of_series(1000), progress=lambda d, t: calls.append((d, t)))
    finally:
        timer.cancel()
    assert calls and calls[-1][0] < calls[-1][1] == 2000  # stopped before the last series


def test_the_gil_is_released_while_the_table_runs():
    done = threading.Event()
    thread = threading.Thread(target=lambda: (stickslip.table(**grid_of_series(16)), done.set()))
    count = 0
    thread.start()
    while not done.is_set() and thread.is_alive():
        count += 1
        time.sleep(0.001)
    thread.join()
    assert done.is_set()
    assert count > 20  # the main thread ran Python all along (held, it would not have run at all)
