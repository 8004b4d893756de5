"""stickslip from Python: the command line's own functions, numpy arrays out (docs/python.md).

    impact(kappa=..., mu=..., e_n=..., angle=...)  -> dict, the fields `stickslip impact` prints
    table(kappa=[...], mu=[...], e_n=[...], angles=array) -> dict of numpy columns and metadata
    calibrate(angle, beta=..., fit=[...], fix={...})  -> dict: calibration.json's content, the fit curve
    Scene(path=None).set("law.mu", 10)             -> a bed scene (`stickslip bed --scene/--set`)
    run_bed(scene, out=None, engine=None)          -> Run: summary, profiles, contacts
    read_run(directory)                            -> Run of a finished `stickslip bed` or `analyze` directory

An argument left at None takes the command line's default. A refused value raises ValueError
(stickslip.ParameterError) or TypeError with the command line's message, which names the parameter.
Long calls release the GIL, call `progress` about once a second (a bed) or after each series (a
table), and stop on Ctrl-C with KeyboardInterrupt, leaving no partial output.
"""
import json as _json
import os

from . import _core
from .run import Run, read_run

__all__ = ["impact", "table", "calibrate", "Scene", "run_bed", "read_run", "Run", "ParameterError", "__version__"]

__version__ = _core.version
ParameterError = _core.ParameterError


def _given(arguments):
    """The keyword arguments that were given (None: the command line's default)."""
    return {k: v for k, v in arguments.items() if v is not None}


def _real(name, value):
    """A real number (None: not given), refused by name otherwise, in the words of the C++ refusals."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) and not hasattr(value, "__float__"):
        raise TypeError("parameter %s = %r is not accepted; required: a real number" % (name, value))
    return float(value)


def _command(function, arguments):
    """What the outputs record as their command: the call, as typed (numpy arrays shortened)."""
    def shown(v):
        if hasattr(v, "__fspath__"):
            v = os.fspath(v)
        text = repr(v.tolist() if hasattr(v, "tolist") else v)
        return text if len(text) <= 80 else text[:77] + "..."
    return "stickslip.%s(%s)" % (function, ", ".join("%s=%s" % (k, shown(v)) for k, v in arguments.items()))


def impact(*, kappa=None, mu=None, e_n=None, angle=None, contact=None, integrator=None, gamma_n=None,
           gamma_t_ratio=None, end_rule=None, k_n=None, speed=None, steps_per_tc=None, phase=None, rtol=None,
           spin_i=None, spin_j=None):
    """One binary impact: the dict `stickslip impact` prints as JSON (README "impact output").

    Keywords as the CLI's options: kappa (--kappa), mu, e_n (--en), angle (degrees), contact ("pair" |
    "wall"), integrator ("reference" | "cvode" | "cvode-adams" | "cvode-bdf" | "verlet"), gamma_n
    (--gamma-n: the LAMMPS convention, overrides e_n), gamma_t_ratio, end_rule ("overlap" | "force"),
    k_n (--kn), speed, steps_per_tc, phase, rtol, spin_i and spin_j (3 numbers each).
    """
    args = _given(dict(kappa=kappa, mu=mu, e_n=e_n, angle=angle, contact=contact, integrator=integrator,
                       gamma_n=gamma_n, gamma_t_ratio=gamma_t_ratio, end_rule=end_rule, k_n=k_n, speed=speed,
                       steps_per_tc=steps_per_tc, phase=phase, rtol=rtol, spin_i=spin_i, spin_j=spin_j))
    return _json.loads(_core.impact(args, _command("impact", args)))


def table(*, kappa=None, mu=None, e_n=None, angles=None, angle_range=None, paper=None, end_rule=None, contact=None,
          integrator=None, steps_per_tc=None, phases=None, rtol=None, gamma_t_ratio=None, refine_step=None,
          refine_window=None, distribution=None, progress=None):
    """A table of impacts over a grid, as `stickslip table` computes it (all cores, GIL released).

    Lists (a single value is a list of one): kappa, mu, e_n, angles (degrees; any iterable, numpy
    arrays too), end_rule, contact. angle_range = (start, stop, step) in place of angles; paper=True
    fills every list not given from the paper's grid. integrator, steps_per_tc, phases, rtol,
    gamma_t_ratio, refine_step, refine_window, distribution as the CLI's options.
    progress(done, total) is called after each series of angles.

    Returns a dict: "columns" (the columns of --out, numpy arrays: float64, words as str arrays),
    "series" (the columns of --boundaries; "regimes" and "boundaries_deg" a list per series),
    "metadata" (code_version, command, impacts, wall_seconds, and the header of the CSV),
    "csv" and "boundaries_csv" (the text the CLI writes to --out and --boundaries).
    """
    import numpy as np
    args = _given(dict(kappa=kappa, mu=mu, e_n=e_n, angles=angles, angle_range=angle_range, paper=paper,
                       end_rule=end_rule, contact=contact, integrator=integrator, steps_per_tc=steps_per_tc,
                       phases=phases, rtol=rtol, gamma_t_ratio=gamma_t_ratio, refine_step=refine_step,
                       refine_window=refine_window, distribution=distribution))
    result = _core.table(args, _command("table", args), progress)
    for part in ("columns", "series"):
        for name, column in result[part].items():
            if name not in ("regimes", "boundaries_deg") and isinstance(column, list):
                result[part][name] = np.array(column, dtype=str)
    header = [line[2:] for line in result["csv"].splitlines() if line.startswith("# ")]
    result["metadata"] = {
        "code_version": __version__,
        "command": _command("table", args),
        "impacts": result.pop("impacts"),
        "wall_seconds": result.pop("wall_seconds"),
        "header": header,
    }
    return result


def calibrate(angle=None, beta=None, e_t=None, e_n=None, *, beta_err=None, e_t_err=None, e_n_err=None, data=None,
              fit=None, fix=None, bounds=None, contact=None, end_rule=None, dt_tolerance=None, max_steps_per_tc=None,
              k_n=None, mass=None, diameter=None, grid=None, starts=None, progress=None):
    """LSD parameters fitted to measured restitution, as `stickslip calibrate` fits them (docs/calibration.md).

    The measurements: angle (degrees) with one or more of beta, e_t, e_n (arrays of one length), each
    with its *_err (one standard deviation) or, on every column, none; or data, a CSV file as `--data`
    reads it. fit: a list of kappa, mu, gamma_t_ratio, e_n (`--fit`); fix: {"e_n": 0.98} (`--fix`);
    bounds: {"kappa": (0.5, 1)} (`--bounds`); contact ("wall" | "pair"), end_rule ("overlap" | "force" |
    "both", `--end`), dt_tolerance, max_steps_per_tc, k_n (`--kn`), mass, diameter, grid, starts as the
    CLI's options. progress(stage, done, total) is called after each grid point, local fit and time step
    rung (stage "grid", "local fits", "time step").

    Returns a dict: "calibration" (calibration.json's content), "fit" (fit.csv's columns: numpy float64
    arrays, regime a str array), "law" (law.json's content), "fit_csv" and "lammps" (the text of fit.csv
    and lammps.in).
    """
    import numpy as np
    if data is not None and hasattr(data, "__fspath__"):
        data = os.fsdecode(data)
    args = _given(dict(angle=angle, beta=beta, e_t=e_t, e_n=e_n, beta_err=beta_err, e_t_err=e_t_err, e_n_err=e_n_err,
                       data=data, fit=fit, fix=fix, bounds=bounds, contact=contact, end_rule=end_rule,
                       dt_tolerance=dt_tolerance, max_steps_per_tc=max_steps_per_tc, k_n=k_n, mass=mass,
                       diameter=diameter, grid=grid, starts=starts))
    result = _core.calibrate(args, _command("calibrate", args), progress)
    for part in ("calibration", "law"):
        result[part] = _json.loads(result[part])
    result["fit"]["regime"] = np.array(result["fit"]["regime"], dtype=str)
    return result


class Scene:
    """A bed scene (bulk/README.md "Scene"): a scene file or the built-in paper scene, with settings.

    Scene()                 the built-in scene (= bulk/scene/scenes/default.json)
    Scene("my.json")        a scene file on top of the defaults (`stickslip bed --scene`)
    scene.set("law.mu", 10) `--set law.mu=10`: a dotted key, an unknown one refused by name
    scene.to_dict(), Scene.from_dict(d)
    """

    def __init__(self, path=None):
        if path is not None and not isinstance(path, (str, bytes)) and not hasattr(path, "__fspath__"):
            raise TypeError("parameter path = %r is not accepted; required: a path to a scene file" % (path,))
        self._json = _core.scene_json(None if path is None else os.fsdecode(path))

    @classmethod
    def from_dict(cls, scene):
        """The scene of a dict (as to_dict gives), strictly: an unknown key or a wrong type refused by name."""
        if not isinstance(scene, dict):
            raise TypeError("parameter scene = %r is not accepted; required: a dict" % (type(scene).__name__,))
        s = cls.__new__(cls)
        s._json = _core.scene_from_json(_json.dumps(scene))
        return s

    def set(self, key, value):
        """`--set key=value`: value a number, a bool, a list or dict (as JSON) or a string. Returns self."""
        if not isinstance(key, str):
            raise TypeError("parameter key = %r is not accepted; required: a string" % (key,))
        text = value if isinstance(value, str) else _json.dumps(value)
        self._json = _core.apply_setting(self._json, "%s=%s" % (key, text))
        return self

    def validate(self, time=None):
        """What `stickslip bed` refuses before it starts (ValueError naming the parameter)."""
        _core.validate_scene(self._json, _real("time", time))
        return self

    def to_dict(self):
        return _json.loads(self._json)

    def __getitem__(self, key):
        value = self.to_dict()
        for part in key.split("."):
            value = value[int(part)] if isinstance(value, list) else value[part]
        return value

    def copy(self):
        return Scene.from_dict(self.to_dict())

    def __repr__(self):
        d = self.to_dict()
        return "stickslip.Scene(engine=%r, number_density=%r, base_length=%r, law.mu=%r, %d stages)" % (
            d["engine"], d["number_density"], d["base_length"], d["law"]["mu"], len(d["stages"]))


def run_bed(scene=None, out=None, *, engine=None, time=None, plots=False, force=False, progress=None):
    """`stickslip bed` on `scene` (a Scene, a dict or a scene file; None: the built-in scene).

    out: the run directory (summary.json, profiles.csv, contacts.csv, beta_table.csv,
    checkpoint.bin; PNG plots with plots=True), refused if it exists unless force=True; None: a
    temporary directory, removed once read. engine: "soft" | "event" (`--set engine=...`; None: the
    scene's). time: `--time`. progress(p) is called about once a second with a dict (time,
    total_time, stage, steps, planned_steps, wall_seconds).

    Returns the Run (read_run of the directory). Ctrl-C or an exception in progress stops the run:
    `out` is then left as a killed `stickslip bed` leaves it (absent, or its last checkpoint).
    """
    import tempfile
    if scene is None:
        scene = Scene()
    elif isinstance(scene, dict):
        scene = Scene.from_dict(scene)
    elif isinstance(scene, (str, bytes)) or hasattr(scene, "__fspath__"):
        scene = Scene(scene)
    elif not isinstance(scene, Scene):
        raise TypeError("parameter scene = %r is not accepted; required: a Scene, a dict or a scene file path"
                        % (type(scene).__name__,))
    if engine is not None:
        if not isinstance(engine, str):
            raise TypeError("parameter engine = %r is not accepted; required: soft | event" % (engine,))
        scene = scene.copy().set("engine", engine)
    time = _real("time", time)
    arguments = _given(dict(out=out, engine=engine, time=time))
    command = _command("run_bed", arguments)
    if out is None:
        with tempfile.TemporaryDirectory(prefix="stickslip-run-") as tmp:
            target = os.path.join(tmp, "run")
            _core.run_bed(scene._json, target, time, force, plots, progress, command)
            return read_run(target, keep_path=False)
    target = os.fsdecode(out)
    _core.run_bed(scene._json, target, time, force, plots, progress, command)
    return read_run(target)
