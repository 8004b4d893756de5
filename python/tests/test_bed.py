"""stickslip.Scene, run_bed and read_run against `stickslip bed` / `stickslip analyze`: the same
scene, the same files (but for the command line), arrays of the CSVs' columns, refusals in the
CLI's words, and an interrupted run leaving nothing half-written."""
import json
import os
import shutil
import signal
import threading

import numpy as np
import pytest

import stickslip
from conftest import SMALL_SCENE, SOURCE_DIR, run_cli


def files_in(d):
    return sorted(os.listdir(d)) if os.path.isdir(d) else None


def without_command(text):
    return [line for line in text.splitlines() if not line.startswith("# command: ")]


# summary.json keys that measure the machine, not the run.
RUN_KEYS = {"command", "wall_seconds", "events_per_second", "collisions_per_second", "steps_per_second",
            "particle_steps_per_second"}


def comparable_summary(path):
    with open(path) as f:
        j = json.load(f)
    return {k: v for k, v in j.items() if k not in RUN_KEYS and not k.endswith("_per_second")}


@pytest.fixture(scope="module", params=["soft", "event"])
def runs(request, tmp_path_factory):
    """The small scene (seed 7) run by the CLI and by run_bed into sibling directories."""
    d = tmp_path_factory.mktemp("bed_" + request.param)
    r = run_cli(["bed", "--scene", SMALL_SCENE, "--set", "seed=7", "--set", "engine=" + request.param, "--out",
                 d / "cli", "--quiet", "--no-plots"])
    assert r.exit_code == 0, r.err
    run = stickslip.run_bed(stickslip.Scene(SMALL_SCENE).set("seed", 7), out=d / "py", engine=request.param)
    return d / "cli", d / "py", run


def test_the_run_directory_is_the_clis(runs):
    cli, py, _ = runs
    assert files_in(py) == files_in(cli)
    for name in ("profiles.csv", "contacts.csv", "beta_table.csv"):
        assert without_command((py / name).read_text()) == without_command((cli / name).read_text()), name
    assert comparable_summary(py / "summary.json") == comparable_summary(cli / "summary.json")
    assert (py / "checkpoint.bin").read_bytes() == (cli / "checkpoint.bin").read_bytes()


def test_the_run_holds_the_directorys_columns(runs):
    _, py, run = runs
    assert run.path == str(py)
    assert run.summary == json.loads((py / "summary.json").read_text())
    for table, name in ((run.profiles, "profiles.csv"), (run.contacts, "contacts.csv")):
        lines = [line for line in (py / name).read_text().splitlines() if not line.startswith("#")]
        assert list(table.dtype.names) == lines[0].split(",")
        assert table.shape == (len(lines) - 1,)
    assert run.profiles["z"].dtype == np.float64 and run.profiles["count"].dtype == np.int64
    assert run.contacts["i"].dtype == np.int64 and run.contacts["kind"].dtype.kind == "U"
    assert len(run.contacts) > 0 and np.all(np.isfinite(run.contacts["e_n"]))
    # The profile's first bin, as printed.
    first = (py / "profiles.csv").read_text().splitlines()
    first = [line for line in first if not line.startswith("#")][1].split(",")
    assert float(first[0]) == run.profiles["z"][0] and int(first[1]) == run.profiles["count"][0]
    assert run.metadata["code_version"] == stickslip.__version__
    # The call, its path relative to the repository as the CLI's commands are (no machine paths).
    assert run.metadata["command"] == "stickslip.run_bed(out=%r, engine=%r)" % (
        os.path.relpath(py, SOURCE_DIR), run.summary["scene"]["engine"])


def test_the_scene_is_the_clis(runs):
    cli, _, run = runs
    scene = stickslip.Scene(SMALL_SCENE).set("seed", 7).set("engine", run.summary["scene"]["engine"])
    assert scene.to_dict() == json.loads((cli / "summary.json").read_text())["scene"]
    assert stickslip.Scene.from_dict(scene.to_dict()).to_dict() == scene.to_dict()
    assert scene["law.mu"] == 0.5 and scene["stages.1.steps_per_tc"] == 20


def test_out_none_leaves_no_directory():
    run = stickslip.run_bed(stickslip.Scene(SMALL_SCENE).set("stages.1.duration", 0.2), engine="event")
    assert run.path is None and run.summary["samples"] > 0 and len(run.profiles) > 0


def test_read_run_reads_a_cli_run(runs):
    cli, _, _ = runs
    run = stickslip.read_run(cli)
    assert run.summary["command"].split()[1] == "bed"
    with pytest.raises(ValueError, match="no summary.json"):
        stickslip.read_run(cli / "nope")


def test_read_run_of_a_run_that_kept_no_contacts(runs, tmp_path):
    """`--keep none`: no contacts.csv, Run.contacts is None; the summary and profiles are the default run's."""
    cli, _, run = runs
    lean = tmp_path / "lean"
    r = run_cli(["bed", "--scene", SMALL_SCENE, "--set", "seed=7", "--set", "engine=" + run.summary["scene"]["engine"],
                 "--out", lean, "--quiet", "--no-plots", "--keep", "none"])
    assert r.exit_code == 0, r.err
    assert files_in(lean) == ["beta_table.csv", "profiles.csv", "summary.json"]
    kept_none = stickslip.read_run(lean)
    assert kept_none.contacts is None and "no contacts" in repr(kept_none)
    assert len(stickslip.read_run(cli).contacts) > 0
    assert comparable_summary(lean / "summary.json") == comparable_summary(cli / "summary.json")
    assert without_command((lean / "profiles.csv").read_text()) == without_command((cli / "profiles.csv").read_text())


@pytest.mark.parametrize("key,value", [("law.mu", -1), ("number_density", 0), ("stages.0.steps_per_tc", 0.5)])
def test_a_bad_value_is_refused_in_the_clis_words(key, value, tmp_path):
    r = run_cli(["bed", "--set", "%s=%s" % (key, value), "--out", tmp_path / "cli", "--quiet", "--no-plots"])
    assert r.exit_code == 2
    with pytest.raises(ValueError) as e:
        stickslip.run_bed(stickslip.Scene().set(key, value), out=tmp_path / "py")
    assert str(e.value) == r.error()
    assert files_in(tmp_path) == []


def test_an_unknown_key_is_refused_by_set_in_the_clis_words(tmp_path):
    r = run_cli(["bed", "--set", "law.nu=1", "--out", tmp_path / "cli"])
    assert r.exit_code == 2
    with pytest.raises(ValueError) as e:
        stickslip.Scene().set("law.nu", 1)
    assert str(e.value) == r.error()
    with pytest.raises(ValueError, match="law.nu"):
        stickslip.Scene.from_dict({"law": {"nu": 1}})


def test_refusals_of_arguments(tmp_path):
    (tmp_path / "taken").mkdir()
    with pytest.raises(ValueError, match=r"^parameter out = .*taken is not accepted; required: a new directory"):
        stickslip.run_bed(SMALL_SCENE, out=tmp_path / "taken")
    with pytest.raises(ValueError) as e:
        stickslip.run_bed(SMALL_SCENE, out=tmp_path / "a", time=-1)
    assert str(e.value) == run_cli(["bed", "--time", "-1", "--out", tmp_path / "a"]).error().replace("--time", "time")
    with pytest.raises(TypeError, match=r"^parameter time = '1' is not accepted; required: a real number"):
        stickslip.Scene().validate(time="1")
    with pytest.raises(ValueError, match=r"^parameter engine = warp is not accepted; required: soft \| event"):
        stickslip.run_bed(SMALL_SCENE, out=tmp_path / "a", engine="warp")
    with pytest.raises(TypeError, match=r"^parameter scene = 'int' is not accepted"):
        stickslip.run_bed(3)
    with pytest.raises(TypeError, match=r"^parameter engine = 1 is not accepted"):
        stickslip.run_bed(SMALL_SCENE, engine=1)
    assert leftovers(tmp_path) == ["taken"] and files_in(tmp_path / "taken") == []


def long_scene(checkpoints):
    """The small scene for minutes of wall time: stopped after about 1 s (the first progress report)."""
    return (stickslip.Scene(SMALL_SCENE).set("stages.1.duration", 5000.0)
            .set("checkpoint_interval", 0.5 if checkpoints else 0.0))


def leftovers(tmp_path):
    """The files in tmp_path but the lock files DIR.lock, which `stickslip bed` leaves too (bulk/io/output.hpp)."""
    return [n for n in files_in(tmp_path) if not n.endswith(".lock")]


def test_an_exception_in_progress_stops_the_run_and_writes_nothing(tmp_path):
    calls = []

    def stop(p):
        calls.append(p)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        stickslip.run_bed(long_scene(False), out=tmp_path / "run", progress=stop)
    assert len(calls) == 1 and 0 < calls[0]["steps"] < calls[0]["planned_steps"]
    assert set(calls[0]) == {"time", "total_time", "stage", "steps", "planned_steps", "wall_seconds"}
    assert leftovers(tmp_path) == []  # no run directory, no staging directory


def test_ctrl_c_leaves_the_last_checkpoint_which_the_cli_continues(tmp_path):
    # SIGINT while the run is inside C++ with the GIL released: the next progress check raises.
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            stickslip.run_bed(long_scene(True), out=tmp_path / "run")
    finally:
        timer.cancel()
    # As a killed `stickslip bed` leaves it: the run directory holds only a complete checkpoint.
    assert leftovers(tmp_path) == ["run"] and files_in(tmp_path / "run") == ["checkpoint.bin"]
    # ... which the CLI reads back (the deck of the checkpoint's state).
    r = run_cli(["bed", "--restart", tmp_path / "run", "--export-lammps", tmp_path / "in.bed",
                 "--lammps-contact-window", "0", "--lammps-dump-limit", "1000"])
    assert r.exit_code == 0, r.err


def test_read_run_of_a_lammps_analysis(tmp_path):
    lmp = shutil.which("lmp")
    if lmp is None:
        pytest.skip("lmp (LAMMPS) is not on PATH: install Debian's lammps")
    import subprocess
    stages = ('stages=[{"name":"equilibrate","duration":1,"steps_per_tc":10,"sample":false},'
              '{"name":"sample","duration":1,"steps_per_tc":20,"sample":true}]')
    r = run_cli(["bed", "--scene", SMALL_SCENE, "--set", stages, "--export-lammps", "in.bed",
                 "--lammps-contact-window", "1"], cwd=tmp_path)
    assert r.exit_code == 0, r.err
    subprocess.run([lmp, "-in", "in.bed", "-log", "lammps.log", "-screen", "none"], cwd=tmp_path, check=True,
                   timeout=120)
    r = run_cli(["analyze", "--lammps", ".", "--out", "lammps", "--no-plots"], cwd=tmp_path)
    assert r.exit_code == 0, r.err
    run = stickslip.read_run(tmp_path / "lammps")
    assert run.summary["engine"] == "lammps" and run.metadata["engine"].startswith("lammps")
    assert len(run.profiles) > 0 and run.profiles["count"].sum() > 0
    assert len(run.contacts) == run.summary["contacts_recorded"]
