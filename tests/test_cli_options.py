"""Options every command shares: bad values are one line and exit 2 before any work."""

import json

import pytest
from cli_helpers import one_line_error, run
from conftest import REAL_MESHES


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["bench", "normals", "--repeat", "0"], "--repeat: '0': expected a whole number >= 1"),
        (["bench", "normals", "--subdivisions", "foo"], "--subdivisions: 'foo' is not a whole number"),
        (["bench", "normals", "--subdivisions", "7,12"], "'12': expected a subdivision level between 0 and 9"),
        (["bench", "normals", "--flip", "2"], "--flip: '2': expected a number between 0 and 1"),
        (["bench", "render", "--rounds", "-3"], "--rounds: '-3': expected a whole number >= 1"),
        (["normals", "x.obj", "-o", "y.obj", "--sharp-corners", "maybe"], "--sharp-corners: invalid choice"),
        (["view", "--samples", "0"], "--samples: '0': expected a whole number >= 1"),
        (["render", "x.obj", "-o", "y.png", "--edge-tangent", "bent"], "--edge-tangent: invalid choice"),
        (["view", "--edge-tangent", "bent"], "--edge-tangent: invalid choice"),
        (["view", "--exit-after", "0"], "--exit-after: '0': expected a whole number >= 1"),
        ([], "the following arguments are required: COMMAND"),
    ],
)
def test_bad_options_are_one_line(args, message):
    one_line_error(run(*args), message, "--help")


def test_version():
    import app

    p = run("--version")
    assert p.returncode == 0 and p.stdout.strip() == f"phong-revisited {app.version()}"


def test_normals_sharp_corners_reaches_the_engine_and_the_report(tmp_path):
    """On the knight (spikes: corners whose fan mean faces away from their face) the report
    counts the same corners either way; only --sharp-corners face replaces them."""
    reports = {}
    for mode in ("average", "face"):
        rep = tmp_path / f"{mode}.json"
        p = run("normals", REAL_MESHES / "decimated-knight.off", "-o", tmp_path / f"{mode}.obj", "--report", rep,
                "--sharp-corners", mode)  # fmt: skip
        assert p.returncode == 0, p.stderr
        reports[mode] = json.loads(rep.read_text())
    assert reports["average"]["sharp_corners"] == "average" and reports["face"]["sharp_corners"] == "face"
    away = reports["average"]["facing_away_corners"]
    assert away > 0 and reports["face"]["facing_away_corners"] == away
    assert reports["average"]["fallback_corners"] == 0 and reports["face"]["fallback_corners"] == away
