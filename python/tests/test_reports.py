# validate, info and cull return the reports the command writes with --json.
import json
import os
import subprocess

import pytest

import covariant
from conftest import EXAMPLES, arrays_scene

CLI = os.environ.get("COVARIANT_CLI")
needs_cli = pytest.mark.skipif(not CLI, reason="COVARIANT_CLI (the built command) is not set")


def command_json(*arguments):
    result = subprocess.run([CLI, *arguments, "--json", "-"], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode in (0, 1), result.stderr
    return json.loads(result.stdout[result.stdout.index("{"):])


@needs_cli
def test_info_is_the_commands(tmp_path):
    path = str(EXAMPLES / "shear.json")
    assert covariant.info(covariant.load(path), instances=True) == \
        command_json("info", path, "--instances")


@needs_cli
def test_cull_counts_are_the_commands():
    path = str(EXAMPLES / "mirror.json")
    ours, theirs = covariant.cull(covariant.load(path)), command_json("cull", path)
    assert ours.keys() == theirs.keys()
    timing = {"ns_per_triangle", "setup_ns_per_instance"}
    for mine, its in zip(ours["spaces"], theirs["spaces"]):
        assert {k: v for k, v in mine.items() if k not in timing} == \
            {k: v for k, v in its.items() if k not in timing}
    assert ours["disagreements"] == theirs["disagreements"] == 0


@needs_cli
def test_validate_is_the_commands(tmp_path):
    path = str(EXAMPLES / "nonuniform_scale.json")
    page = tmp_path / "page.html"
    ours = covariant.validate(covariant.load(path), resolution=(80, 60), report=str(page))
    theirs = command_json("validate", path, "--resolution", "80x60")
    # The command hashes the file it read; the module has a scene, not a file.
    assert ours.keys() == theirs.keys() - {"scene_sha256"}
    assert ours["pass"] == theirs["pass"]
    drop = {"build_seconds", "render_seconds", "scene_sha256", "mrays_per_second"}
    strip = lambda report: {k: v for k, v in report.items() if k not in drop and k != "stats"}
    assert strip(ours)["variants"] == strip(theirs)["variants"]
    text = page.read_text()
    assert text.lstrip().lower().startswith("<!doctype html") and "nonuniform" in text


def test_validate_of_a_scene_from_arrays_passes():
    report = covariant.validate(arrays_scene(), resolution=(64, 48))
    assert report["pass"] is True
    assert report["scene"] == "<arrays>"
    transforms = report["transforms"]
    assert transforms["rigid"] + transforms["similarity"] + transforms["anisotropic"] == 3
    assert transforms["mirror"] == 1


def test_validate_compares_the_variants_paths():
    report = covariant.validate(covariant.load(str(EXAMPLES / "shear.json")), resolution=(48, 36),
                                integrator="path", max_bounces=2)
    assert report["pass"] is True
    assert report["integrator"] == "path" and report["max_bounces"] == 2
    for variant in report["variants"]:
        assert [f["bounce"] for f in variant["forks"]] == [0, 1, 2]
        untied = sum(f["forks"] - f["ties"] for f in variant["forks"])
        assert (untied == 0) == (variant["expected"] == "equal"), variant["name"]
    with pytest.raises(covariant.InputError):
        covariant.validate(arrays_scene(), integrator="paths")


def test_no_page_is_written_when_validate_fails_its_arguments(tmp_path):
    page = tmp_path / "page.html"
    with pytest.raises(covariant.InputError):
        covariant.validate(arrays_scene(), spp=0, report=str(page))
    assert not page.exists()


def same_shape(ours, theirs, where="bench"):
    """The same keys at every level, numbers where the command has numbers and flags where it has
    flags: the figures themselves are timings and differ from run to run, and so does whether a
    spread is `noisy`."""
    if isinstance(theirs, dict):
        assert isinstance(ours, dict) and ours.keys() == theirs.keys(), where
        for key in theirs:
            same_shape(ours[key], theirs[key], where + "/" + key)
    elif where.endswith("/noisy_figures"):  # which figures were noisy differs from run to run
        assert isinstance(ours, list), where
    elif isinstance(theirs, list):
        assert isinstance(ours, list) and len(ours) == len(theirs), where
        for k, (mine, its) in enumerate(zip(ours, theirs)):
            same_shape(mine, its, where + "/" + str(k))
    elif isinstance(theirs, bool):
        assert isinstance(ours, bool), where
    elif isinstance(theirs, (int, float)):
        assert isinstance(ours, (int, float)) and not isinstance(ours, bool), where
    else:
        assert ours == theirs, where


@needs_cli
def test_bench_is_the_commands():
    ours = covariant.bench(sections=["hit_transform"])
    theirs = command_json("bench", "--quick", "--sections", "hit_transform")
    assert list(ours) == list(theirs)
    assert "normal_matrix" not in ours and ours["quick"] is True
    same_shape(ours, theirs)
    assert ours["hit_transform"]["ns_per_hit"] > 0 and ours["peak_rss_bytes"] > 0


def test_bench_errors_name_the_argument():
    with pytest.raises(covariant.InputError) as error:
        covariant.bench(sections="normal_matrx")
    assert error.value.location == "sections" and "normal_matrix" in str(error.value)
    with pytest.raises(covariant.InputError) as error:
        covariant.bench(sections="scaling", scaling_counts=[0])
    assert error.value.location == "scaling_counts"
    with pytest.raises(covariant.InputError) as error:
        covariant.bench(threads=-1)
    assert error.value.location == "threads"
