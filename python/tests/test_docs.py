"""docs/python.md's Python blocks run as written, in order, in a scratch directory."""
import os
import re

from conftest import SOURCE_DIR


def test_the_worked_example_runs_as_written(tmp_path, monkeypatch, capsys):
    with open(os.path.join(SOURCE_DIR, "docs", "python.md"), encoding="utf-8") as f:
        page = f.read()
    blocks = re.findall(r"^```python\n(.*?)^```", page, flags=re.S | re.M)
    assert len(blocks) == 3
    monkeypatch.chdir(tmp_path)
    namespace = {}
    printed = []
    for block in blocks:
        exec(compile(block, "docs/python.md", "exec"), namespace)
        printed.append(capsys.readouterr().out)
    assert all((tmp_path / png).stat().st_size > 0 for png in ("beta_gamma.png", "bed_profiles.png", "calibration.png"))
    assert sorted(os.listdir(tmp_path / "example_out" / "bed")) == [
        "beta_table.csv", "checkpoint.bin", "contacts.csv", "profiles.csv", "summary.json"]
    # The numbers the page prints: K of the bed run and its standard error; the calibration's line.
    k, err = (float(x) for x in printed[1].split())
    assert (round(k, 3), round(err, 3)) == (1.034, 0.098)
    line = printed[2].strip()
    assert line == "kappa = 0.771 +- 0.017, mu = 0.0936 +- 0.0041" and ("prints `%s`" % line) in page
