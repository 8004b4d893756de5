"""stickslip.calibrate against `stickslip calibrate` with the same arguments: calibration.json and
law.json bit for bit (but for the command, the data file's name and the timing), fit.csv's text, the
fit curve's arrays the numbers fit.csv printed, dtypes and shapes, refusals in the CLI's words,
progress and Ctrl-C."""
import csv
import json
import os
import signal
import threading

import numpy as np
import pytest

import stickslip
from conftest import SOURCE_DIR, run_cli

WALL = os.path.join(SOURCE_DIR, "data", "restitution", "synthetic_wall.csv")
KHARAZ = os.path.join(SOURCE_DIR, "data", "restitution", "kharaz2001_alumina_on_glass.csv")


def without_timing(calibration):
    """calibration.json's content less what differs between two runs of one fit: the command, the wall time."""
    c = json.loads(json.dumps(calibration))
    for key in ("command", "fit_wall_seconds"):
        c.pop(key)
    c["time_step"].pop("wall_seconds")
    return c


def cli_calibration(options, out):
    r = run_cli(["calibrate"] + options + ["--out", out, "--no-plots"])
    assert r.exit_code == 0, r.err
    with open(os.path.join(out, "calibration.json")) as f:
        calibration = json.load(f)
    with open(os.path.join(out, "law.json")) as f:
        law = json.load(f)
    with open(os.path.join(out, "fit.csv")) as f:
        fit_csv = f.read()
    return calibration, law, fit_csv


def columns_of(path):
    """The measured columns of a restitution CSV, as numbers (Python's float() and strtod agree)."""
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return {name: np.array([float(r[name]) for r in rows]) for name in rows[0]}


@pytest.fixture(scope="module")
def wall(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("calibrate") / "wall")
    cli = cli_calibration(["--data", WALL, "--fit", "kappa,mu,e_n"], out)
    return cli, stickslip.calibrate(data=WALL, fit=["kappa", "mu", "e_n"])


def test_a_data_file_gives_the_clis_calibration_bit_for_bit(wall):
    (calibration, law, fit_csv), py = wall
    assert without_timing(py["calibration"]) == without_timing(calibration)
    assert py["calibration"]["data_file"] == calibration["data_file"] == WALL
    assert py["calibration"]["command"] == "stickslip.calibrate(data=%r, fit=['kappa', 'mu', 'e_n'])" % WALL
    assert py["law"]["law"] == law["law"]
    assert [l for l in py["fit_csv"].splitlines() if not l.startswith("# command:")] == \
           [l for l in fit_csv.splitlines() if not l.startswith("# command:")]


def test_arrays_give_the_same_fit_as_the_file(wall):
    (calibration, _, _), _ = wall
    c = columns_of(WALL)
    py = stickslip.calibrate(c["angle"], e_t=c["e_t"], e_n=c["e_n"], e_t_err=c["e_t_err"], e_n_err=c["e_n_err"],
                             fit=["kappa", "mu", "e_n"])["calibration"]
    assert py["data_file"] is None and py["data_source"] == []
    for key in ("data_file", "data_source"):
        py.pop(key), calibration.pop(key)
    assert without_timing(py) == without_timing(calibration)


def test_fixed_parameters_bounds_and_the_pair_contact_as_the_cli(tmp_path):
    options = ["--data", KHARAZ, "--contact", "pair", "--fit", "kappa,mu", "--fix", "e_n=0.98,gamma_t_ratio=0.5",
               "--bounds", "kappa=0.5:1.5,mu=0:0.5", "--end", "both", "--grid", "100", "--starts", "3",
               "--dt-tolerance", "0.02", "--max-steps-per-tc", "1000", "--kn", "1e6", "--mass", "2", "--diameter", "0.5"]
    calibration, law, _ = cli_calibration(options, str(tmp_path / "out"))
    c = columns_of(KHARAZ)
    py = stickslip.calibrate(c["angle"], e_t=c["e_t"], contact="pair", fit=["kappa", "mu"],
                             fix={"e_n": 0.98, "gamma_t_ratio": 0.5}, bounds={"kappa": (0.5, 1.5), "mu": [0, 0.5]},
                             end_rule="both", grid=100, starts=3, dt_tolerance=0.02, max_steps_per_tc=1000, k_n=1e6,
                             mass=2, diameter=0.5)
    for key in ("data_file", "data_source"):
        py["calibration"].pop(key), calibration.pop(key)
    assert without_timing(py["calibration"]) == without_timing(calibration)
    assert len(calibration["end_rule_comparison"]) == 2
    assert py["law"]["law"] == law["law"] and law["law"]["k_n"] == 1e6


def test_the_fit_curve_is_fit_csv_at_full_precision(wall):
    (_, _, fit_csv), py = wall
    fit = py["fit"]
    names = ["angle_deg", "e_n", "beta", "e_t", "regime", "walton_e_n", "walton_beta", "walton_e_t"]
    assert list(fit) == names
    rows = [l.split(",") for l in fit_csv.splitlines() if not l.startswith("#")][1:]
    assert len(rows) == 359
    for k, name in enumerate(names):
        column = fit[name]
        assert column.shape == (359,)
        if name == "regime":
            assert column.dtype.kind == "U" and list(column) == [r[k] for r in rows]
        else:
            assert column.dtype == np.float64
            assert ["%.10g" % x for x in column] == [r[k] for r in rows]  # fit.csv: precision 10
    assert fit["angle_deg"][0] == 0.25 and fit["angle_deg"][-1] == 89.75


@pytest.mark.parametrize("kw, options", [
    (dict(fix={"e_n": 2}), ["--fix", "e_n=2"]),
    (dict(fit=["kappa", "nu"]), ["--fit", "kappa,nu"]),
    (dict(bounds={"kappa": (1, 0.5)}), ["--bounds", "kappa=1:0.5"]),
    (dict(end_rule="late"), ["--end", "late"]),
    (dict(contact="floor"), ["--contact", "floor"]),
    (dict(grid=0), ["--grid", "0"]),
    (dict(k_n=-1), ["--kn", "-1"]),
    (dict(dt_tolerance=1.5), ["--dt-tolerance", "1.5"]),
    (dict(max_steps_per_tc=5), ["--max-steps-per-tc", "5"]),
])
def test_refusals_are_value_errors_in_the_clis_words(kw, options, tmp_path):
    base = dict(fit=["kappa", "mu"], fix={"e_n": 1})
    base.update(kw)
    with pytest.raises(ValueError) as e:
        stickslip.calibrate(data=KHARAZ, **base)
    cli_options = ["--data", KHARAZ, "--fit", "kappa,mu", "--fix", "e_n=1"]
    for i in range(0, len(options), 2):  # the test's option replaces the base one of that name
        if options[i] in cli_options:
            del cli_options[cli_options.index(options[i]):cli_options.index(options[i]) + 2]
    r = run_cli(["calibrate"] + cli_options + options + ["--out", tmp_path / "out"])
    assert r.exit_code == 2 and not (tmp_path / "out").exists()
    # The same words; the parameter under its keyword's name (--fix e_n: fix['e_n'], --kn: k_n).
    py_name, py_rest = str(e.value).split(" = ", 1)
    cli_name, cli_rest = r.error().split(" = ", 1)
    assert py_rest == cli_rest
    expected = {"--fix e_n": "parameter fix['e_n']", "--bounds kappa": "parameter bounds['kappa']", "--end": "parameter end_rule",
                "--kn": "parameter k_n", "--grid": "parameter grid", "--fit": "parameter fit", "contact": "parameter contact",
                "--dt-tolerance": "parameter dt_tolerance", "--max-steps-per-tc": "parameter max_steps_per_tc"}
    assert py_name == expected[cli_name.replace("parameter ", "")], (py_name, cli_name)


def test_bad_measurements_are_refused_by_name():
    with pytest.raises(ValueError, match=r"^parameter e_t \(row 2\) = 1.5 is out of range; allowed: \[0, 1\]"):
        stickslip.calibrate([10, 20, 30], e_t=[0.5, 1.5, 0.5], fit="kappa", fix={"mu": 0.5, "e_n": 1})
    with pytest.raises(ValueError, match=r"^parameter beta = a column of another length"):
        stickslip.calibrate([10, 20, 30], beta=[0.5, 0.5], fit="kappa", fix={"mu": 0.5, "e_n": 1})
    with pytest.raises(ValueError, match=r"^parameter angle = not given"):
        stickslip.calibrate(beta=[0.5, 0.5], fit="kappa", fix={"mu": 0.5, "e_n": 1})
    with pytest.raises(ValueError, match=r"^parameter beta_err = given is not accepted; required: its column beta"):
        stickslip.calibrate([10, 20], e_t=[0.5, 0.5], beta_err=[0.1, 0.1], fit="kappa", fix={"mu": 0.5, "e_n": 1})
    with pytest.raises(ValueError, match=r"^parameter data = .* required: either a file or the measurements, not both"):
        stickslip.calibrate([10, 20], e_t=[0.5, 0.5], data=KHARAZ, fit="kappa", fix={"mu": 0.5, "e_n": 1})
    with pytest.raises(ValueError, match=r"^parameter data = no/such.csv is not accepted; required: a readable file"):
        stickslip.calibrate(data="no/such.csv", fit="kappa", fix={"mu": 0.5, "e_n": 1})


def test_wrong_types_name_the_parameter():
    with pytest.raises(TypeError, match=r"^parameter fix = \[1\] is not accepted; required: a dict of parameter names"):
        stickslip.calibrate(data=KHARAZ, fit="kappa", fix=[1])
    with pytest.raises(TypeError, match=r"^parameter bounds = \{'kappa': 1\} is not accepted; required: a dict"):
        stickslip.calibrate(data=KHARAZ, fit="kappa", fix={"mu": 0.5, "e_n": 1}, bounds={"kappa": 1})
    with pytest.raises(TypeError, match=r"^parameter grid = 2.5 is not accepted; required: an integer"):
        stickslip.calibrate(data=KHARAZ, fit="kappa", fix={"mu": 0.5, "e_n": 1}, grid=2.5)
    with pytest.raises(TypeError, match=r"^parameter angle = 'abc' is not accepted; required: a real number or"):
        stickslip.calibrate("abc", e_t=[0.5], fit="kappa")


def test_progress_reports_every_stage():
    calls = []
    stickslip.calibrate(data=KHARAZ, fit=["kappa", "mu"], fix={"e_n": 1}, grid=25, max_steps_per_tc=100,
                        progress=lambda *a: calls.append(a))
    stages = [s for s, _, _ in calls]
    assert stages[0] == "grid" and "local fits" in stages and stages[-1] == "time step"
    assert ("grid", 25, 25) in calls and all(1 <= d <= t for s, d, t in calls if s != "time step")


def test_an_exception_in_progress_stops_the_calibration():
    calls = []

    def stop(*args):
        calls.append(args)
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        stickslip.calibrate(data=KHARAZ, fit=["kappa", "mu"], fix={"e_n": 1}, progress=stop)
    assert calls == [("grid", 1, 400)]


def test_ctrl_c_stops_the_calibration():
    # SIGINT while the main thread is inside the fit: checked after each grid point. 90000 grid
    # points of 8 impacts take ~10 s here (the default 400: 0.1 s), so the signal arrives inside the grid.
    calls = []
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            stickslip.calibrate(data=KHARAZ, fit=["kappa", "mu"], fix={"e_n": 1}, grid=90000,
                                progress=lambda *a: calls.append(a))
    finally:
        timer.cancel()
    assert calls and calls[-1][0] == "grid" and calls[-1][1] < calls[-1][2] == 90000
