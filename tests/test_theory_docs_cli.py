"""docs/theory.md examples run as doctests; the shock theory CLI and demo table."""
import doctest
import pathlib

import pytest

import shock_cli
import theory.cli

DOC = pathlib.Path(__file__).resolve().parents[1] / "docs" / "theory.md"


def test_docs_worked_example():
    res = doctest.testfile(str(DOC), module_relative=False,
                           optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    assert res.attempted >= 10
    assert res.failed == 0


@pytest.mark.parametrize("argv,expect", [
    (["theory", "radius", "--d", "2", "--t", "1e3", "--t0", "35.8", "--R0", "10.3"], "28.21850557"),
    (["theory", "time", "--d", "2", "--R", "30", "--t0", "35.8", "--R0", "10.3"], "1296.02"),
    (["theory", "sticky", "--a", "1", "--v0", "1", "--t", "100"], "| 100 |   13 |"),
    (["theory", "scaling", "--d", "2"], "-1.5"),
    (["theory", "scales", "--E0", "1", "--N", "0.1", "--r", "0.5", "--rho0", "1", "--d", "2"], "26.66666667"),
])
def test_cli(argv, expect, capsys):
    assert shock_cli.main(argv) == 0
    out = capsys.readouterr().out
    assert expect in out


def test_cli_radius_independent_value(capsys):
    # R = R0 y, y from d=2 Lambert W closed form: 1 + W((1000/35.8 - 1)/e)
    from scipy.special import lambertw
    import numpy as np
    y = 1 + lambertw((1000 / 35.8 - 1) / np.e).real
    shock_cli.main(["theory", "radius", "--d", "2", "--t", "1e3", "--t0", "35.8", "--R0", "10.3"])
    assert f"{10.3 * y:.10g}" in capsys.readouterr().out


def test_demo_table(capsys):
    assert theory.cli.demo_table() == 0
    out = capsys.readouterr().out
    assert "large-time" in out and "sticky" in out
    assert "33.36430536" in out  # y(1e16), d = 2 (cf. lambertw)
