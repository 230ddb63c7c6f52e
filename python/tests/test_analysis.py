"""The dict-returning functions equal the CLI's JSON documents for the same inputs."""
import math

import pytest

import gaitcmp
from conftest import cli_json, run_cli

GAIT_FILES = ["c3d/pig/PiG_Motion-FlatFoot-Full.c3d", "c3d/pig/PiG_Motion-FlatFoot-One.c3d",
              "c3d/pig/PiG_Motion3_FF.c3d", "c3d/c3d.org/sample09/PlugInC3D.c3d"]


def same(a, b, path="$"):
    """Equal documents; floats equal to the last bit except for JSON's text round trip (1e-12). The
    tests comparing with the CLI use the command_line_terms fixture: the module words the ways out of
    its messages as keyword arguments, the CLI as options."""
    if isinstance(a, float) or isinstance(b, float):
        assert isinstance(a, (int, float)) and isinstance(b, (int, float)), f"{path}: {a!r} vs {b!r}"
        assert math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12), f"{path}: {a!r} vs {b!r}"
    elif isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), f"{path}: keys {sorted(a)} vs {sorted(b)}"
        for k in a:
            same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{path}: length {len(a)} vs {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    else:
        assert a == b, f"{path}: {a!r} vs {b!r}"


@pytest.mark.parametrize("name", GAIT_FILES)
@pytest.mark.parametrize("markerset,convention", [("pig-sagittal", "clinical"), ("paper", "interior")])
@pytest.mark.usefixtures("command_line_terms")
def test_angles_equal_cli(shared, gaitcmp_bin, name, markerset, convention):
    path = shared / name
    proc = run_cli(gaitcmp_bin, "angles", path, "--markerset", markerset, "--convention", convention,
                   "--format", "json", check=False)
    if proc.returncode != 0:  # e.g. the paper set needs CLAV: the module must fail the same way
        with pytest.raises(gaitcmp.C3DError):
            gaitcmp.angles(path, markerset=markerset, convention=convention)
        return
    import json
    same(gaitcmp.angles(str(path), markerset=markerset, convention=convention), json.loads(proc.stdout))


@pytest.mark.parametrize("name", GAIT_FILES[:3])
@pytest.mark.parametrize("model", ["pig", "file"])
@pytest.mark.usefixtures("command_line_terms")
def test_model_angles_equal_cli(shared, gaitcmp_bin, name, model):
    path = shared / name
    import json
    same(gaitcmp.angles(path, model=model), json.loads(run_cli(gaitcmp_bin, "angles", path, "--model", model,
                                                               "--format", "json").stdout))


@pytest.mark.parametrize("name", GAIT_FILES)
@pytest.mark.parametrize("source", ["auto", "kinematic"])
@pytest.mark.usefixtures("command_line_terms")
def test_events_equal_cli(shared, gaitcmp_bin, name, source):
    path = shared / name
    same(gaitcmp.events(path, source=source), cli_json(gaitcmp_bin, "events", path, "--source", source, "--json"))


@pytest.mark.parametrize("name", GAIT_FILES)
@pytest.mark.parametrize("cycle,side", [("all", "both"), ("middle", "left"), ("1", "right")])
@pytest.mark.usefixtures("command_line_terms")
def test_cycles_equal_cli(shared, gaitcmp_bin, name, cycle, side):
    path = shared / name
    doc = gaitcmp.cycles(gaitcmp.read_c3d(path), cycle=cycle, side=side)
    same(doc, cli_json(gaitcmp_bin, "cycles", path, "--cycle", cycle, "--side", side, "--json"))
    assert doc["cycles"], "the test files all have complete cycles"


def test_arguments_that_would_change_nothing_are_refused(shared):
    # As the CLI refuses them: the paper's marker processing with the model's angles, and the
    # kinematic detector with the file's events.
    path = shared / GAIT_FILES[0]
    for kwargs in ({"markerset": "paper"}, {"convention": "clinical"}, {"lowpass": 6.0}):
        with pytest.raises(ValueError, match="apply to model='paper' only"):
            gaitcmp.angles(path, model="pig", **kwargs)
    # max_gap fills the markers of the paper's angles and of Plug-in Gait, not the outputs in a file.
    with pytest.raises(ValueError, match="max_gap fills the markers' gaps"):
        gaitcmp.angles(path, model="file", max_gap=0)
    assert gaitcmp.angles(path, model="pig", max_gap=5)["notes"][1].startswith("gap filling: modified-Akima")
    assert gaitcmp.angles(path, model="pig")["notes"][1] == "gap filling: off (as Vicon's model)"
    for fn in (gaitcmp.events, gaitcmp.cycles):
        with pytest.raises(ValueError, match="method chooses the kinematic detector"):
            fn(path, source="file", method="coordinate")
        assert fn(path, source="file")["warnings"] is not None  # the file's events, no method given
    assert gaitcmp.events(path, source="kinematic", method="velocity")["source"] == "kinematic:velocity"


def test_a_cycle_number_is_an_int_or_a_str():
    t = gaitcmp.synth(cycles=4)
    assert gaitcmp.cycles(t, cycle=2) == gaitcmp.cycles(t, cycle="2")
    assert len(gaitcmp.cycles(t, cycle=2, side="left")["cycles"]) == 1
    assert gaitcmp.compare(t, t, cycle=1) == gaitcmp.compare(t, t, cycle="1")
    for bad in (True, 1.5, None):
        with pytest.raises(TypeError, match="cycle must be"):
            gaitcmp.cycles(t, cycle=bad)
    # The library's own refusals name the keyword argument, not the command line's --cycle.
    with pytest.raises(gaitcmp.C3DError, match="^synth: cycle=9: the left side has only 3 complete cycle"):
        gaitcmp.cycles(t, cycle=9, side="left")
    with pytest.raises(gaitcmp.C3DError, match="^synth: cycle=0: expected first, middle, last, all or a number from 1$"):
        gaitcmp.cycles(t, cycle=0)
    with pytest.raises(gaitcmp.C3DError, match="^synth: cycle='second': expected first"):
        gaitcmp.cycles(t, cycle="second")
    with pytest.raises(gaitcmp.C3DError, match="^synth: markers=3: the model writes at least"):
        gaitcmp.synth(markers=3)


def test_cycles_of_a_synthetic_walk_match_its_truth(tmp_path):
    # Independent of the CLI: the generator's contacts are known before the code runs.
    t = gaitcmp.synth(cycles=4, speed=1.3)
    doc = gaitcmp.cycles(t, source="file")
    strikes = {side: [e["frame"] for e in t.events if e["context"] == side and e["label"] == "Foot Strike"]
               for side in ("Left", "Right")}
    for c in doc["cycles"]:
        if c["complete"]:
            s = strikes[c["side"]]
            assert c["start_frame"] in s and s[s.index(c["start_frame"]) + 1] == c["end_frame"]
            assert c["speed_m_s"] == pytest.approx(1.3, rel=0.05)


@pytest.mark.parametrize("options,cli", [
    ({}, []),
    ({"markerset": "pig-sagittal", "convention": "clinical", "time": "normalize", "cycle": "all"},
     ["--markerset", "pig-sagittal", "--convention", "clinical", "--time", "normalize", "--cycle", "all"]),
    ({"markerset": "pig-sagittal", "side": "left", "table_frames": [0, 10, 20]},
     ["--markerset", "pig-sagittal", "--side", "left", "--table-frames", "0,10,20"]),
    ({"model": "file", "normative": "NORMATIVE", "normative_speed": "Slow"},
     ["--model", "file", "--normative", "NORMATIVE", "--normative-speed", "Slow"]),
    ({"model": "pig", "settings": ["MarkerDiameter=16", "Bodymass=60"], "max_gap": 3, "cycle": "first"},
     ["--model", "pig", "--set", "MarkerDiameter=16", "--set", "Bodymass=60", "--max-gap", "3", "--cycle", "first"]),
    ({"model": "pig", "static_b": "STATIC", "flat_foot": True, "time": "normalize"},
     ["--model", "pig", "--static-b", "STATIC", "--flat-foot", "--time", "normalize"]),
])
@pytest.mark.usefixtures("command_line_terms")
def test_compare_equals_cli_summary(shared, gaitcmp_bin, options, cli, tmp_path):
    a = shared / "c3d/pig/PiG_Motion-FlatFoot-Full.c3d"
    b = shared / "c3d/pig/PiG_Motion-FlatFoot-One.c3d"
    # The normative data by file, so neither side depends on the folder it runs in.
    files = {"NORMATIVE": str(shared / "normative" / "schwartz2008.json"),
             "STATIC": str(shared / "c3d/pig/PiG_Calibration-FlatFoot-One.c3d")}
    options = {k: files.get(v, v) if isinstance(v, str) else v for k, v in options.items()}
    cli = [files.get(v, v) for v in cli]
    proc = run_cli(gaitcmp_bin, "compare", a, b, *cli, "--format", "json", "--no-plots", check=False)
    if proc.returncode != 0:
        with pytest.raises(gaitcmp.C3DError):
            gaitcmp.compare(a, b, **options)
        return
    import json
    expected = json.loads(proc.stdout)
    got = gaitcmp.compare(str(a), gaitcmp.read_c3d(b), **options)
    # The command line is the one place where the two differ: it records how each was called.
    for doc in (expected, got):
        doc.pop("command_line", None)
        doc.get("context", {}).pop("command_line", None)
    same(got, expected)


def test_trial_and_path_give_the_same_documents(shared):
    path = shared / "c3d/pig/PiG_Motion-FlatFoot-One.c3d"
    t = gaitcmp.read_c3d(path)
    assert gaitcmp.cycles(t) == gaitcmp.cycles(path)
    assert gaitcmp.events(t) == gaitcmp.events(str(path))


def test_compare_output_folder_equals_cli(shared, gaitcmp_bin, tmp_path):
    a = shared / "c3d/pig/PiG_Motion-FlatFoot-Full.c3d"
    b = shared / "c3d/pig/PiG_Motion-FlatFoot-One.c3d"
    run_cli(gaitcmp_bin, "compare", a, b, "--markerset", "pig-sagittal", "-o", tmp_path / "cli", "--no-plots")
    doc = gaitcmp.compare(a, b, markerset="pig-sagittal", output=tmp_path / "py")
    import json
    assert json.loads((tmp_path / "py" / "summary.json").read_text()) == json.loads(json.dumps(doc))
    for name in ("differences.csv", "tables.csv", "tables.md"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert not (tmp_path / "py" / "plots").exists() and (tmp_path / "py" / "report.html").exists()
    gaitcmp.compare(a, b, markerset="pig-sagittal", output=tmp_path / "figs", plots=True)
    pngs = list((tmp_path / "figs" / "plots").glob("*.png"))
    assert pngs and all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)


PIG = "c3d/pig/"
SETS = [
    # (condition A, condition B, keyword arguments, the same as command-line options)
    ([PIG + "PiG_Motion-FlatFoot-Full.c3d", PIG + "PiG_Motion3_FF.c3d"], [PIG + "PiG_Motion-FlatFoot-One.c3d"],
     {"model": "file", "normative": "NORMATIVE"}, ["--model", "file", "--normative", "NORMATIVE"]),
    ([PIG + "PiG_Motion3_FF.c3d"], [PIG + "PiG_Motion-FlatFoot-Full.c3d", PIG + "PiG_Motion-FlatFoot-One.c3d"],
     {"model": "pig", "static_a": PIG + "PiG_Calibration3_FF.c3d", "flat_foot": True, "settings": ["MarkerDiameter=16"],
      "max_gap": 5, "alpha": 0.01, "side": "left"},
     ["--model", "pig", "--static-a", PIG + "PiG_Calibration3_FF.c3d", "--flat-foot", "--set", "MarkerDiameter=16",
      "--max-gap", "5", "--alpha", "0.01", "--side", "left"]),
    ([PIG + "PiG_Motion-FlatFoot-Full.c3d", PIG + "PiG_Motion3_FF.c3d"], [PIG + "PiG_Motion-FlatFoot-One.c3d",
                                                                         PIG + "PiG_Motion-FlatFoot-Full.c3d"],
     {"markerset": "pig-sagittal", "convention": "clinical", "spm_unit": "trial"},
     ["--markerset", "pig-sagittal", "--convention", "clinical", "--spm-unit", "trial"]),
]


@pytest.mark.parametrize("a,b,options,cli", SETS)
@pytest.mark.usefixtures("command_line_terms")
def test_compare_sets_equals_cli_summary(shared, gaitcmp_bin, a, b, options, cli):
    # Paths in the shared folder; the normative data by file, so neither side depends on the folder it runs in.
    norm = str(shared / "normative" / "schwartz2008.json")
    resolve = lambda v: norm if v == "NORMATIVE" else str(shared / v) if isinstance(v, str) and v.startswith(PIG) else v
    options = {k: resolve(v) for k, v in options.items()}
    cli = [resolve(v) for v in cli]
    a, b = [shared / p for p in a], [shared / p for p in b]
    import json
    expected = json.loads(run_cli(gaitcmp_bin, "compare", *a, "--vs", *b, *cli, "--format", "json", "--no-plots").stdout)
    got = gaitcmp.compare_sets([str(a[0])] + [gaitcmp.read_c3d(p) for p in a[1:]], b, **options)
    assert got.pop("command_line") == "gaitcmp.compare_sets (Python)"
    expected.pop("command_line")
    same(got, expected)


def test_compare_sets_output_folder_and_warnings(shared, tmp_path):
    full, one = shared / PIG / "PiG_Motion-FlatFoot-Full.c3d", shared / PIG / "PiG_Motion-FlatFoot-One.c3d"
    doc = gaitcmp.compare_sets([full], [one, full], model="file", output=tmp_path / "out")
    import json
    assert json.loads((tmp_path / "out" / "summary.json").read_text()) == json.loads(json.dumps(doc))
    assert (tmp_path / "out" / "report.html").exists() and not (tmp_path / "out" / "plots").exists()
    # One trial in both conditions is allowed (a check of the method), and said first in the warnings.
    assert doc["warnings"][0] == f"{full}: this trial is in both conditions (also as {full}): its cycles are on both sides of every test"
    assert [r["role"] for r in doc["recordings"]] == ["A", "B", "B"]


def test_compare_sets_refuses_what_would_change_nothing(shared):
    full, one = shared / PIG / "PiG_Motion-FlatFoot-Full.c3d", shared / PIG / "PiG_Motion-FlatFoot-One.c3d"
    cal = shared / PIG / "PiG_Calibration3_FF.c3d"
    with pytest.raises(TypeError, match="a must be a list of trials or paths"):
        gaitcmp.compare_sets(full, [one])  # a lone path is not a condition
    with pytest.raises(ValueError, match="b: each condition needs at least one trial"):
        gaitcmp.compare_sets([full], [])
    with pytest.raises(ValueError, match="given twice in condition A: each trial counts once"):
        gaitcmp.compare_sets([full, str(full)], [one])
    for kwargs, message in [({"model": "file", "markerset": "paper"}, "apply to model='paper' only"),
                            ({"model": "file", "max_gap": 3}, "max_gap fills the markers' gaps"),
                            ({"normative": "schwartz2008"}, "normative data are Plug-in Gait curves"),
                            ({"model": "file", "static_a": cal}, "apply to model='pig'"),
                            ({"model": "pig", "flat_foot": True}, "flat_foot: is an option of the static calibration"),
                            ({"model": "file", "alpha": 0.7}, "alpha 0.7 is not an error rate"),
                            ({"model": "file", "spm_unit": "subject"}, "spm_unit must be one of cycle, trial"),
                            ({"model": "file", "normative_speed": "Walk"}, "normative_speed must be one of"),
                            ({"model": "sideways"}, "model must be one of paper, pig, file")]:
        with pytest.raises(ValueError, match=message):
            gaitcmp.compare_sets([full], [one], **kwargs)
    with pytest.raises(gaitcmp.C3DError):
        gaitcmp.compare_sets([full], [shared / "no-such-file.c3d"])


def test_compare_sets_tells_trials_made_in_memory_apart_and_reads_a_first(tmp_path):
    # Synthetic trials all have the source "synth": different objects are different trials.
    a = [gaitcmp.synth(seed=1, variation=1.0), gaitcmp.synth(seed=2, variation=1.0)]
    b = [gaitcmp.synth(seed=3, variation=1.0)]
    doc = gaitcmp.compare_sets(a, b)
    assert not any("in both conditions" in w for w in doc["warnings"]), doc["warnings"]
    assert len(doc["recordings"]) == 3
    with pytest.raises(ValueError, match="given twice in condition A"):
        gaitcmp.compare_sets([a[0], a[0]], b)  # the same object twice
    # A is read before B, as the CLI reads them: the error names A's file.
    for fn, args in ((gaitcmp.compare, (tmp_path / "a.c3d", tmp_path / "b.c3d")),
                     (gaitcmp.compare_sets, ([tmp_path / "a.c3d"], [tmp_path / "b.c3d"]))):
        with pytest.raises(gaitcmp.C3DError) as e:
            fn(*args)
        assert e.value.file.endswith("a.c3d"), e.value.file
