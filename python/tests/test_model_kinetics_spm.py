"""gaitcmp.model, gaitcmp.forceplates (Trial.forceplates) and gaitcmp.spm against the CLI's JSON, and
spm against spm1d's published results (../shared/data/spm)."""
import json

import numpy as np
import pytest

import gaitcmp
from conftest import REPO, cli_json, run_cli

PIG = "c3d/pig/PiG_Motion-FlatFoot-Full.c3d"
PIG_STATIC = "c3d/pig/PiG_Calibration-FlatFoot-Full.c3d"


def series_close(array, listed, tol):
    """A numpy N x 3 array against the CLI's rounded [[x, y, z] | null, ...]."""
    assert array.shape == (len(listed), 3)
    expected = np.array([v if v is not None else [np.nan] * 3 for v in listed], dtype=float)
    np.testing.assert_array_equal(np.isnan(array).any(axis=1), np.isnan(expected).any(axis=1))
    np.testing.assert_allclose(array, expected, rtol=0, atol=tol, equal_nan=True)


@pytest.mark.parametrize("case,paired", [("t2_SimulatedTwoLocalMax", False), ("paired_PlantarArchAngle", True)])
def test_spm_equals_cli_and_spm1d(shared, gaitcmp_bin, case, paired):
    a = np.loadtxt(shared / "spm" / f"{case}_A.csv", delimiter=",", ndmin=2)
    b = np.loadtxt(shared / "spm" / f"{case}_B.csv", delimiter=",", ndmin=2)
    doc = gaitcmp.spm(a, b, paired=paired)
    args = ["--paired"] if paired else []
    cli = cli_json(gaitcmp_bin, "spm", shared / "spm" / f"{case}_A.csv", shared / "spm" / f"{case}_B.csv", *args,
                   "--format", "json")
    assert doc.keys() == cli.keys()
    np.testing.assert_allclose(doc["t"], cli["t"], rtol=1e-12)
    assert doc["t_critical"] == pytest.approx(cli["t_critical"], rel=1e-12)
    # spm1d 0.4's own result (computed before this code existed).
    ref = json.loads((shared / "spm" / f"{case}.json").read_text())
    np.testing.assert_allclose(doc["t"], ref["t"], rtol=1e-6, atol=1e-9)
    assert doc["t_critical"] == pytest.approx(ref["t_critical"], rel=1e-6)
    assert [(c["sign"], round(c["start"], 3), round(c["end"], 3)) for c in doc["clusters"]] == \
        [(c["sign"], round(c["start"], 3), round(c["end"], 3)) for c in ref["clusters"]]


def test_spm_bad_arguments_are_value_errors():
    with pytest.raises(ValueError):
        gaitcmp.spm(np.zeros(10), np.zeros((3, 10)))
    for alpha in (0.7, 0.0, float("nan")):  # an argument: a plain ValueError, not a bad input (C3DError)
        with pytest.raises(ValueError, match="not an error rate") as e:
            gaitcmp.spm(np.random.default_rng(1).normal(size=(3, 10)), np.zeros((3, 10)), alpha=alpha)
        assert not isinstance(e.value, gaitcmp.C3DError)
    with pytest.raises(ValueError):  # a C3DError (bad input): one curve cannot give a variance
        gaitcmp.spm(np.ones((1, 10)), np.ones((3, 10)))


@pytest.mark.parametrize("name", [PIG, "c3d/c3d.org/sample15/FP1.C3D"])
def test_forceplates_equal_cli(shared, gaitcmp_bin, name):
    path = shared / name
    cli = cli_json(gaitcmp_bin, "forceplates", path, "--format", "json")
    t = gaitcmp.read_c3d(path)
    doc = t.forceplates
    assert [p["number"] for p in doc["plates"]] == [p["number"] for p in cli["plates"]] and doc["plates"]
    for got, ref in zip(doc["plates"], cli["plates"]):
        for k in ("type", "channels", "corners", "centre", "cal_matrix_applied", "baseline_subtracted", "reversed"):
            assert got[k] == ref[k], k
        for k in ("force", "moment", "cop", "free_moment"):
            series_close(got[k], ref[k], 0.5e-4 + 1e-9)  # the CLI rounds to 1e-4
    off = gaitcmp.forceplates(path, cop_threshold=1e9)
    assert all(np.isnan(p["cop"]).all() for p in off["plates"])


def test_model_equals_cli(shared, gaitcmp_bin):
    dyn, st = shared / PIG, shared / PIG_STATIC
    cli = cli_json(gaitcmp_bin, "model", dyn, "--static", st, "--format", "json")
    doc = gaitcmp.model(str(dyn), static=gaitcmp.read_c3d(st))
    assert doc.keys() == cli.keys()
    for k in ("model", "point_rate", "first_frame", "frames", "subject"):
        assert doc[k] == cli[k], k
    assert {k: v for k, v in doc["static"].items() if k != "file"} == \
        pytest.approx({k: v for k, v in cli["static"].items() if k != "file"})
    assert list(doc["outputs"]) == list(cli["outputs"])
    for name, listed in cli["outputs"].items():
        series_close(doc["outputs"][name], listed, 0.5e-6 + 1e-9)  # the CLI rounds to 1e-6
    # Plug-in Gait's knee flexion follows Vicon's own output stored in the file (loose: the model
    # team's tests hold the exact figures).
    t = gaitcmp.read_c3d(dyn)
    vicon = t.points[t.marker_index("LKneeAngles")][:, 0]
    ours = doc["outputs"]["LKneeAngles"][:, 0]
    both = ~np.isnan(vicon) & ~np.isnan(ours)
    assert both.sum() > 100 and np.corrcoef(vicon[both], ours[both])[0, 1] > 0.99


def test_model_settings_and_errors(shared, tmp_path):
    dyn = shared / PIG
    base = gaitcmp.model(dyn)
    wider = gaitcmp.model(dyn, settings=["LKneeWidth=125"])
    assert base["subject"]["LKneeWidth"] == {"value": 105.0, "source": "PROCESSING"}  # the file's PROCESSING
    assert wider["subject"]["LKneeWidth"]["value"] == 125
    # A wider knee moves the knee joint centre, so the knee angle changes; the right side does not.
    assert not np.allclose(wider["outputs"]["LKneeAngles"], base["outputs"]["LKneeAngles"], equal_nan=True)
    np.testing.assert_array_equal(wider["outputs"]["RKneeAngles"], base["outputs"]["RKneeAngles"])
    with pytest.raises(gaitcmp.C3DError):
        gaitcmp.model(dyn, settings=["LKneeWidth"])
    with pytest.raises(gaitcmp.C3DError):
        gaitcmp.model(dyn, subject=str(tmp_path / "missing.vsk"))
    with pytest.raises(ValueError, match="flat_foot: is an option of the static calibration"):
        gaitcmp.model(dyn, flat_foot=True)  # no static trial: it would change nothing


def test_model_max_gap_equals_cli(shared, gaitcmp_bin):
    dyn = shared / PIG
    assert gaitcmp.model(dyn)["max_gap"] == 0 and gaitcmp.model(dyn)["gap_fill"] == []  # as Vicon's model
    doc = gaitcmp.model(dyn, max_gap=3)
    cli = cli_json(gaitcmp_bin, "model", dyn, "--max-gap", "3", "--format", "json")
    assert doc["max_gap"] == cli["max_gap"] == 3
    assert doc["gap_fill"] == cli["gap_fill"] and len(doc["gap_fill"]) == 14  # every marker the model read
    for bad in (-1, 100001):  # the CLI's --max-gap range
        with pytest.raises(ValueError, match=f"max_gap must be 0 to 100000 frames, not {bad}"):
            gaitcmp.model(dyn, max_gap=bad)
    assert gaitcmp.model(dyn, max_gap=None)["max_gap"] == 0


def test_model_messages_name_keyword_arguments(shared):
    # The ways out are spelt as this module takes them, not as the command line's --set.
    doc = gaitcmp.model(shared / PIG, settings=["MarkerDiamter=16"])
    assert "give gaitcmp.model(..., settings=['MarkerDiameter=16']) to reproduce its outputs" in doc["warnings"][-2]
    assert doc["warnings"][-1] == ("settings=['MarkerDiamter=16']: the lower-body model uses no measurement named "
                                   "MarkerDiamter; it changes nothing")
    assert not any("--" in w for w in doc["warnings"])
    with pytest.raises(gaitcmp.C3DError, match="^settings: 'LKneeWidth' is not NAME=VALUE$") as e:
        gaitcmp.model(shared / PIG, settings=["LKneeWidth"])
    assert e.value.file == "settings"
    assert gaitcmp.model(shared / PIG, settings=["LKneeWidth=125"])["subject"]["LKneeWidth"]["source"] == "settings"
    with pytest.raises(gaitcmp.C3DError, match=r"\(give them in the PROCESSING group, a \.vsk file or settings=\['NAME=VALUE'\] "
                                               r"\(gaitcmp\.model's subject= and settings=\)\)$"):
        gaitcmp.model(gaitcmp.synth(cycles=3))  # the synthetic walker carries no subject measurements


def test_file_arguments_take_os_pathlike(shared, tmp_path):
    # subject=, markerset= and normative= name files as static= and output= do: str, bytes or
    # os.PathLike (they raised pybind11's "incompatible function arguments" TypeError for a Path).
    vsk = tmp_path / "subject.vsk"
    vsk.write_text('<?xml version="1.0" encoding="UTF-8" standalone="no" ?>\n<KinematicModel MODEL="PlugInGait"><Parameters>'
                   '<StaticParameter NAME="LeftKneeWidth" VALUE="111.5"/></Parameters></KinematicModel>\n')
    dyn = shared / PIG
    by_path = gaitcmp.model(dyn, subject=vsk)
    assert by_path["subject"]["LKneeWidth"]["value"] == 111.5
    np.testing.assert_array_equal(by_path["outputs"]["LKneeAngles"], gaitcmp.model(dyn, subject=str(vsk))["outputs"]["LKneeAngles"])
    sagittal = gaitcmp.angles(dyn, markerset="pig-sagittal")
    preset = REPO / "markersets" / "pig-sagittal.toml"
    assert gaitcmp.angles(dyn, markerset=preset)["angles"] == sagittal["angles"]
    normative = shared / "normative" / "schwartz2008.json"
    a = gaitcmp.compare(dyn, dyn, model="file", normative=normative)
    assert a == gaitcmp.compare(dyn, dyn, model="file", normative=str(normative))
    with pytest.raises(TypeError, match="expected a path"):
        gaitcmp.model(dyn, subject=3)
