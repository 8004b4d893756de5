"""A finished run directory of `stickslip bed` or `stickslip analyze --lammps`, read into numpy."""
import json
import os

__all__ = ["Run", "read_run"]


class Run:
    """summary: summary.json (dict). profiles, contacts: profiles.csv, contacts.csv as numpy structured
    arrays (run.profiles["T_x"], run.profiles.dtype.names); an empty cell is NaN; contacts is None for a
    run that kept no contacts.csv (a sweep point without --keep contacts). metadata: the
    files' "# key: value" header (code_version, command, engine, dt, scene, ...). path: the directory
    (None for a run_bed(out=None) whose temporary directory is gone)."""

    def __init__(self, path, summary, profiles, contacts, metadata):
        self.path, self.summary, self.profiles, self.contacts, self.metadata = path, summary, profiles, contacts, metadata

    def __repr__(self):
        return "stickslip.Run(path=%r, engine=%r, %d profile bins, %s contacts)" % (
            self.path, self.summary.get("engine"), len(self.profiles),
            "no" if self.contacts is None else len(self.contacts))


def _column(values):
    """One CSV column: int64 if every cell is an integer, float64 if a number or empty (NaN), else str."""
    import numpy as np
    try:
        return np.array([int(v) for v in values], dtype=np.int64)
    except ValueError:
        pass
    try:
        return np.array([float(v) if v != "" else float("nan") for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=str)


def read_csv(path):
    """A stickslip CSV: "# " header lines (returned as a dict of their "key: value" lines), one line
    of column names, rows. Returns (structured array, header)."""
    import numpy as np
    header, names, rows = {}, None, []
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("#"):
                key, sep, value = line[1:].strip().partition(": ")
                if sep and key not in header:
                    header[key] = value
            elif names is None:
                names = line.split(",")
            elif line:
                rows.append(line.split(","))
    if names is None:
        raise ValueError("%s: no line of column names" % path)
    for n, row in enumerate(rows):
        if len(row) != len(names):
            raise ValueError("%s: row %d has %d cells, the header %d" % (path, n + 1, len(row), len(names)))
    columns = [_column([row[k] for row in rows]) for k in range(len(names))]
    dtype = [(name, c.dtype) for name, c in zip(names, columns)]
    table = np.empty(len(rows), dtype=dtype)
    for name, c in zip(names, columns):
        table[name] = c
    return table, header


def read_run(directory, keep_path=True):
    """The Run of a finished run directory (summary.json, profiles.csv, contacts.csv)."""
    directory = os.fsdecode(directory)
    summary_path = os.path.join(directory, "summary.json")
    if not os.path.isfile(summary_path):
        raise ValueError("parameter directory = %s is not accepted; required: a finished run directory "
                         "(no summary.json there)" % directory)
    with open(summary_path, encoding="utf-8") as f:
        summary = json.load(f)
    profiles, metadata = read_csv(os.path.join(directory, "profiles.csv"))
    contacts_path = os.path.join(directory, "contacts.csv")  # absent where the run kept none (--keep)
    contacts = read_csv(contacts_path)[0] if os.path.isfile(contacts_path) else None
    return Run(directory if keep_path else None, summary, profiles, contacts, metadata)
