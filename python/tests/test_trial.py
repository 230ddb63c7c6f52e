"""gaitcmp.read_c3d / write_c3d / Trial: values equal the CLI's export, arrays are views, errors."""
import copy
import copyreg
import gc
import io
import json
import pickle

import numpy as np
import pytest

import gaitcmp
from conftest import cli_json, run_cli

PIG_FULL = "c3d/pig/PiG_Motion-FlatFoot-Full.c3d"
# Files with analogs, a first frame > 1, DEC and MIPS encodings, and integer storage.
EXPORT_FILES = [PIG_FULL, "c3d/others/shd01.c3d", "c3d/c3d.org/sample01/Eb015vi.c3d",
                "c3d/c3d.org/sample01/Eb015si.c3d", "c3d/others/FunctionalLHip.c3d"]


@pytest.mark.parametrize("name", EXPORT_FILES)
def test_values_equal_cli_export(shared, gaitcmp_bin, name):
    path = shared / name
    ref = cli_json(gaitcmp_bin, "export", path, "--format", "json")
    t = gaitcmp.read_c3d(path)
    assert t.point_labels[: len(ref["point_labels"])] == ref["point_labels"]
    assert t.point_rate == ref["point_rate"]
    assert t.first_frame == ref["first_frame"]
    assert t.frames == ref["frames"]
    assert t.points.shape == (len(t.point_labels), ref["frames"], 3)
    for m, label in enumerate(ref["point_labels"]):
        expected = np.array([s if s is not None else [np.nan] * 3 for s in ref["points"][m]], dtype=np.float32)
        np.testing.assert_array_equal(t.points[m], expected, err_msg=label)
        np.testing.assert_array_equal(t.valid[m], [s is not None for s in ref["points"][m]])
    assert t.analog_labels == ref["analog_labels"]
    assert t.analog_rate == ref["analog_rate"]
    expected = np.array(ref["analogs"], dtype=np.float32).reshape(len(ref["analog_labels"]), -1)
    np.testing.assert_array_equal(t.analogs, expected)
    assert [(e["context"], e["label"], e["frame"]) for e in t.events] == \
        [(e["context"], e["label"], e["frame"]) for e in ref["events"]]
    np.testing.assert_allclose([e["time_s"] for e in t.events], [e["time"] for e in ref["events"]], rtol=0, atol=1e-9)


def test_arrays_are_read_only_views_that_keep_the_trial_alive(shared):
    t = gaitcmp.read_c3d(shared / PIG_FULL)
    points, valid, residuals, analogs = t.points, t.valid, t.residuals, t.analogs
    # Views of one buffer: two accesses share memory, and the base is the Trial itself.
    assert np.shares_memory(points, t.points)
    assert points.base is t and valid.base is t and residuals.base is t and analogs.base is t
    assert not points.flags.owndata and not points.flags.writeable
    assert points.flags.c_contiguous and points.dtype == np.float32 and valid.dtype == np.bool_
    assert analogs.shape == (len(t.analog_labels), t.frames * t.analog_samples_per_frame)
    with pytest.raises(ValueError):
        points[0, 0, 0] = 1.0
    copy = points.copy()
    address = points.__array_interface__["data"][0]
    del t
    gc.collect()
    # The arrays still hold the trial: same memory, same values.
    assert points.base.frames == copy.shape[1]
    assert points.__array_interface__["data"][0] == address
    np.testing.assert_array_equal(points, copy)
    # Invalid samples are NaN, valid ones are not.
    assert np.array_equal(np.isnan(points).any(axis=2), ~valid)
    assert (residuals[~valid] == -1).all()


def test_parameters_are_typed_and_case_insensitive(shared):
    t = gaitcmp.read_c3d(shared / PIG_FULL)
    p = t.parameters
    assert "POINT" in p and "point" in p
    assert p["point"]["rate"] == pytest.approx(t.point_rate)
    assert isinstance(p["POINT"]["USED"], int) and p["POINT"]["USED"] == len(t.point_labels)
    assert p["POINT"]["LABELS"] == t.point_labels[: len(p["POINT"]["LABELS"])]
    assert p["POINT"].details("LABELS")["type"] == "char"
    scale = p["ANALOG"]["SCALE"]
    assert isinstance(scale, np.ndarray) and scale.dtype == np.float32 and scale.shape == (len(t.analog_labels),)
    corners = p["FORCE_PLATFORM"]["CORNERS"]
    assert corners.shape[1:] == (4, 3)  # C3D dims [3, 4, plates] -> numpy (plates, 4, 3)
    # A copy of the value, read-only: a write would not reach the trial, so it is refused.
    assert not corners.flags.writeable and not scale.flags.writeable
    with pytest.raises(ValueError):
        corners[0, 0, 0] = 0.0
    assert not p.to_dict()["FORCE_PLATFORM"]["CORNERS"].flags.writeable
    assert not p["FORCE_PLATFORM"].details("CORNERS")["value"].flags.writeable
    assert set(p.to_dict()) == set(p.keys())
    with pytest.raises(KeyError):
        p["NO_SUCH_GROUP"]
    params = t.parameters
    del t
    gc.collect()
    assert params["POINT"]["USED"] > 0  # the view keeps the trial


def test_to_dict_keeps_the_first_of_a_group_stored_twice(shared):
    # -One stores PROCESSING twice: its subject measurements, then an empty group. The dict, like
    # __getitem__, has the first (the later one used to overwrite it).
    t = gaitcmp.read_c3d(shared / "c3d/pig/PiG_Motion-FlatFoot-One.c3d")
    assert list(t.parameters).count("PROCESSING") == 2
    d = t.parameters.to_dict()["PROCESSING"]
    assert len(d) == len(t.parameters["PROCESSING"]) == 35
    assert d["Bodymass"] == pytest.approx(66.5)
    assert d["Bodymass"] == t.parameters["PROCESSING"]["Bodymass"]


@pytest.mark.parametrize("name", ["c3d/others/Empty.c3d"])
def test_corrupted_file_raises_c3derror(shared, name):
    with pytest.raises(gaitcmp.C3DError) as info:
        gaitcmp.read_c3d(shared / name)
    assert isinstance(info.value, ValueError)
    assert "Empty.c3d" in str(info.value) and info.value.file.endswith("Empty.c3d") and info.value.problem


def test_garbage_and_missing_files_raise_c3derror(tmp_path):
    bad = tmp_path / "garbage.c3d"
    bad.write_bytes(b"this is not a C3D file" * 40)
    with pytest.raises(gaitcmp.C3DError, match="garbage.c3d"):
        gaitcmp.read_c3d(bad)
    with pytest.raises(gaitcmp.C3DError, match="missing.c3d"):
        gaitcmp.read_c3d(tmp_path / "missing.c3d")
    with pytest.raises(gaitcmp.C3DError, match="the path is empty"):
        gaitcmp.read_c3d("")
    with pytest.raises(gaitcmp.C3DError, match="the path is empty"):
        gaitcmp.write_c3d(gaitcmp.synth(cycles=1), "")
    # Truncated inside the parameter section: an error or a trial with warnings, never a crash.
    good = tmp_path / "synth.c3d"
    gaitcmp.write_c3d(gaitcmp.synth(cycles=2), good)
    data = good.read_bytes()
    for cut in (10, 512, 700, 1100):
        part = tmp_path / f"cut{cut}.c3d"
        part.write_bytes(data[:cut])
        try:
            t = gaitcmp.read_c3d(part)
        except gaitcmp.C3DError as e:
            assert "cut" in str(e)
        else:
            assert t.warnings


def test_bad_arguments_raise_value_or_type_errors(tmp_path):
    t = gaitcmp.synth(cycles=3)
    with pytest.raises(ValueError, match="convention"):
        gaitcmp.angles(t, convention="sideways")
    with pytest.raises(ValueError, match="source"):
        gaitcmp.events(t, source="psychic")
    with pytest.raises(ValueError):
        gaitcmp.cycles(t, side="middle")
    with pytest.raises(gaitcmp.C3DError):
        gaitcmp.angles(t, markerset="no-such-preset")
    with pytest.raises(ValueError):
        gaitcmp.write_c3d(t, tmp_path / "x.c3d", storage="text")
    with pytest.raises(TypeError):
        gaitcmp.read_c3d(42)
    with pytest.raises(TypeError):
        gaitcmp.Trial()
    with pytest.raises(ValueError):
        gaitcmp.synth(rate=-5)


def test_a_trial_made_without_read_c3d_raises_instead_of_reading_memory():
    # Trial.__new__ bypasses every constructor: the object holds no trial, and each access must say
    # so (it read uninitialised memory, or crashed).
    empty = gaitcmp.Trial.__new__(gaitcmp.Trial)
    for access in (lambda: empty.points, lambda: empty.frames, lambda: repr(empty), lambda: empty.marker_index("x"),
                   lambda: empty.parameters, lambda: gaitcmp.events(empty), lambda: pickle.dumps(empty),
                   lambda: gaitcmp.write_c3d(empty, "/nonexistent/x.c3d")):
        with pytest.raises(TypeError, match="holds no trial"):
            access()


def test_paths_with_a_nul_byte_are_refused(tmp_path):
    # The C library would cut the path at the NUL and open, or write, another file.
    t = gaitcmp.synth(cycles=2)
    gaitcmp.write_c3d(t, tmp_path / "a.c3d")
    with pytest.raises(ValueError, match="null byte"):
        gaitcmp.read_c3d(str(tmp_path / "a.c3d") + "\0junk")
    with pytest.raises(ValueError, match="null byte"):
        gaitcmp.write_c3d(t, str(tmp_path / "b") + "\0junk")
    assert not (tmp_path / "b").exists()
    with pytest.raises(ValueError, match="null byte"):
        gaitcmp.angles(t, markerset="paper\0x")
    # bytes paths, as os.fspath allows, still work
    assert gaitcmp.read_c3d(bytes(tmp_path / "a.c3d")).frames == t.frames


def test_table_frames_of_the_wrong_type_or_size_are_type_and_value_errors():
    t = gaitcmp.synth(cycles=3)
    for bad in (["a"], "30", 1.5):
        with pytest.raises(TypeError, match="table_frames"):
            gaitcmp.compare(t, t, table_frames=bad)
    for bad in ([10 ** 12], 2 ** 70, 0, [-1]):
        with pytest.raises(ValueError, match="table_frames"):
            gaitcmp.compare(t, t, table_frames=bad)
    # numpy integers and arrays are integers too, and give the same tables as Python ints.
    expected = gaitcmp.compare(t, t, table_frames=[0, 10, 20])
    for good in (np.arange(0, 30, 10), [np.int64(0), np.int32(10), 20]):
        assert gaitcmp.compare(t, t, table_frames=good)["options"]["table_frames"] == expected["options"]["table_frames"]
    assert gaitcmp.compare(t, t, table_frames=np.int64(30))["options"]["table_frames"] == "every:30"


@pytest.mark.parametrize("storage", ["float", "integer"])
def test_write_c3d_round_trip(tmp_path, storage):
    t = gaitcmp.synth(cycles=3, variation=1.0, seed=4)
    out = tmp_path / f"round_{storage}.c3d"
    gaitcmp.write_c3d(t, out, storage=storage)
    back = gaitcmp.read_c3d(out)
    assert back.point_labels == t.point_labels and back.frames == t.frames and back.point_rate == t.point_rate
    assert back.storage == ("Float" if storage == "float" else "Integer") or back.storage.lower() == storage
    np.testing.assert_array_equal(back.valid, t.valid)
    if storage == "float":
        np.testing.assert_array_equal(back.points, t.points)
    else:  # integer storage quantises to |POINT:SCALE|
        scale = abs(back.parameters["POINT"]["SCALE"])
        np.testing.assert_allclose(back.points, t.points, rtol=0, atol=scale / 2 + 1e-4)
    assert [(e["context"], e["label"], e["frame"]) for e in back.events] == \
        [(e["context"], e["label"], e["frame"]) for e in t.events]


def test_write_c3d_round_trip_of_a_shared_file(shared, tmp_path):
    t = gaitcmp.read_c3d(shared / PIG_FULL)
    out = tmp_path / "copy.c3d"
    gaitcmp.write_c3d(t, out)
    back = gaitcmp.read_c3d(out)
    np.testing.assert_array_equal(back.points, t.points)
    np.testing.assert_array_equal(back.analogs, t.analogs)
    assert back.analog_labels == t.analog_labels
    assert back.parameters["PROCESSING"]["Bodymass"] == t.parameters["PROCESSING"]["Bodymass"]


def test_pickle_round_trip():
    t = gaitcmp.synth(cycles=2)
    back = pickle.loads(pickle.dumps(t))
    np.testing.assert_array_equal(back.points, t.points)
    assert back.point_labels == t.point_labels


def test_a_pickle_keeps_the_reading_warnings(shared):
    # The bytes re-encoded read back clean: the warnings of the file the trial came from were lost,
    # and cycles() or forceplates() on a trial sent to a worker then gave other warnings.
    t = gaitcmp.read_c3d(shared / "c3d/c3d.org/sample18/bad_parameter_section.c3d")
    assert t.warnings
    back = pickle.loads(pickle.dumps(t))
    assert back.warnings == t.warnings
    assert back.source == t.source
    assert gaitcmp.forceplates(back)["warnings"] == gaitcmp.forceplates(t)["warnings"]


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_every_pickle_protocol_and_copy_round_trip_the_trial_and_its_parameters(protocol):
    # Protocols 0 and 1 (and copy's __reduce__) used to abort the interpreter: their default builds
    # the object through copyreg, which a pybind11 class cannot do.
    t = pickle.loads(pickle.dumps(gaitcmp.synth(cycles=2)))  # a trial read from C3D bytes, with a parameter tree
    back = pickle.loads(pickle.dumps(t, protocol))
    np.testing.assert_array_equal(back.points, t.points)
    assert back.source == t.source
    assert pickle.loads(pickle.dumps(t.parameters, protocol))["POINT"]["RATE"] == 100.0
    group = pickle.loads(pickle.dumps(t.parameters["POINT"], protocol))
    assert group.name == "POINT" and group["USED"] == len(t.point_labels)
    assert copy.copy(t).frames == t.frames and copy.deepcopy(t.parameters["POINT"])["RATE"] == 100.0


def test_a_group_whose_name_appears_twice_pickles_as_itself(shared):
    # Vicon's files hold two PROCESSING groups (the second empty): each comes back as itself.
    t = gaitcmp.read_c3d(shared / "c3d/pig/PiG_Motion-FlatFoot-One.c3d")
    groups = [g for name, g in t.parameters.items() if name == "PROCESSING"]
    assert [len(g) for g in groups] == [35, 0]
    assert [len(pickle.loads(pickle.dumps(g))) for g in groups] == [35, 0]


def test_a_pickle_of_the_earlier_form_still_loads():
    # gaitcmp 0.1.0 pickled a Trial as a protocol-2 object with the state (C3D bytes, name), restored
    # by __setstate__: such pickles (a joblib cache) still load.
    t = gaitcmp.synth(cycles=2)
    state = t.__getstate__()
    assert isinstance(state, tuple) and isinstance(state[0], bytes)

    class EarlierForm(pickle.Pickler):
        def reducer_override(self, obj):
            return (copyreg.__newobj__, (gaitcmp.Trial,), state) if obj is t else NotImplemented

    buf = io.BytesIO()
    EarlierForm(buf, protocol=2).dump(t)
    back = pickle.loads(buf.getvalue())
    np.testing.assert_array_equal(back.points, t.points)


@pytest.mark.parametrize("cls", [gaitcmp.Parameters, gaitcmp.ParameterGroup])
def test_parameter_views_made_without_a_trial_raise_instead_of_crashing(cls):
    # Made by __new__, the view holds nothing: every access used to read unset memory (SIGSEGV).
    empty = cls.__new__(cls)
    for access in (lambda: empty["POINT"], lambda: len(empty), lambda: list(empty), lambda: "x" in empty,
                   lambda: empty.keys(), lambda: pickle.dumps(empty), lambda: copy.copy(empty)):
        with pytest.raises(TypeError, match="holds no value"):
            access()
