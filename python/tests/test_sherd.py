"""The Python module against the CLI it mirrors (issue 9).

Run by ctest (test python_module) with PYTHONPATH=build/python and SHERD_CLI
naming the built `sherd`; by hand:
    PYTHONPATH=build/python SHERD_CLI=build/sherd /usr/bin/python3 -m pytest python/tests
"""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import sherd

CLI = os.environ.get("SHERD_CLI", "sherd")


def write_ply(path, V, F, **properties):
    """An ASCII PLY of V (written as float32, exactly), F and per-vertex int properties."""
    V = np.asarray(V, dtype=np.float32)
    lines = ["ply", "format ascii 1.0", f"element vertex {len(V)}",
             "property float x", "property float y", "property float z"]
    lines += [f"property int {name}" for name in properties]
    lines += [f"element face {len(F)}", "property list uchar int vertex_indices", "end_header"]
    columns = [np.asarray(v).astype(np.int64) for v in properties.values()]
    for i, p in enumerate(V):
        lines.append(" ".join([repr(float(c)) for c in p] + [str(int(c[i])) for c in columns]))
    lines += ["3 %d %d %d" % tuple(t) for t in np.asarray(F)]
    path.write_text("\n".join(lines) + "\n")
    return path


def cli(*args):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)


@pytest.fixture(scope="module")
def brick():
    V, F, gt_facet, gt_fracture = sherd.synth(object="brick", vertices=4000, seed=3)
    return V, F, gt_facet, gt_fracture


def test_synth_arrays(brick):
    V, F, gt_facet, gt_fracture = brick
    assert V.shape[1] == 3 and V.dtype == np.float32
    assert F.shape[1] == 3 and F.dtype.kind in "iu" and F.max() < len(V)
    assert gt_facet.shape == (len(V),) and gt_fracture.shape == (len(V),)
    assert set(np.unique(gt_fracture)) == {0, 1}


def test_result_arrays_and_descriptors(brick):
    V, F, _, _ = brick
    r = sherd.segment(V, F)
    n = len(V)
    for name, dtype in [("segment", np.int32), ("fracture", np.uint8), ("edge", np.uint8), ("roughness", np.float32)]:
        a = getattr(r, name)
        assert a.shape == (n,) and a.dtype == dtype, name
        assert not a.flags.writeable
    assert r.face_count == len(r.faces) == r.segment.max() + 1
    face = r.faces[0]
    assert set(face) == {"id", "type", "vertices", "area", "normal", "mean_roughness", "neighbours",
                         "boundary_length"}
    assert sum(f["vertices"] for f in r.faces) == n
    assert r.lines and set(r.lines[0]) >= {"faces", "kind", "vertices"}
    assert r.lines[0]["vertices"].dtype == np.uint32
    assert r.thresholds["roughness_threshold"]["automatic"]
    assert isinstance(r.warnings, list) and "total" in r.timings
    # The arrays outlive the result object.
    seg = r.segment
    del r
    assert seg.shape == (n,)


@pytest.mark.parametrize("flags", [{}, {"beta": 3.0, "tau": 0.5}, {"roughness_threshold": 0.02},
                                   {"fit_residual": True, "merge_similar": False}])
def test_labels_identical_to_cli(brick, tmp_path, flags):
    V, F, _, _ = brick
    ply = write_ply(tmp_path / "frag.ply", V, F)
    args = []
    for k, v in flags.items():
        args += ["--" + k.replace("_", "-"), str(int(v)) if isinstance(v, bool) else str(v)]
    out = cli("segment", ply, "-o", tmp_path / "out", "-q", *args)
    assert out.returncode == 0, out.stderr
    _, _, labels = sherd.read(tmp_path / "out" / "frag.segmented.ply", properties=True)
    r = sherd.segment(V.astype(np.float64), F.astype(np.int64), **flags)
    np.testing.assert_array_equal(r.segment, labels["segment"])
    np.testing.assert_array_equal(r.fracture, labels["fracture"])
    np.testing.assert_array_equal(r.edge, labels["edge"])
    np.testing.assert_allclose(r.roughness, labels["roughness"], rtol=1e-6)
    report = json.loads((tmp_path / "out" / "frag.json").read_text())
    assert report["roughness_threshold"]["value"] == pytest.approx(r.thresholds["roughness_threshold"]["value"])
    assert len(report["lines"]) == len(r.lines) and len(report["faces"]) == len(r.faces)
    assert report["sherd_version"] == sherd.__version__


def test_keywords_change_the_result_as_flags_do(brick):
    V, F, _, _ = brick
    default = sherd.segment(V, F)
    assert not np.array_equal(default.segment, sherd.segment(V, F, beta=1.0).segment)
    fixed = sherd.segment(V, F, roughness_threshold=1.0)
    assert fixed.thresholds["roughness_threshold"] == pytest.approx(
        {"value": 1.0, "automatic": False, "otsu": 0.0, "separability": 0.0, "weak": False})
    assert sherd.segment(V, F, roughness_threshold="auto").thresholds["roughness_threshold"]["automatic"]
    assert set(sherd.defaults()) >= {"beta", "omega", "tau", "roughness_threshold", "fit_threshold"}


def test_prepared_many_parameter_sets(brick):
    V, F, _, _ = brick
    prepared = sherd.prepare(V, F)
    for beta in (3.0, 6.0):
        np.testing.assert_array_equal(prepared.segment(beta=beta).segment, sherd.segment(V, F, beta=beta).segment)
    with pytest.raises(ValueError):
        prepared.segment(ball_radius=prepared.params["ball_radius"] * 2)


@pytest.mark.parametrize("kwargs, error, word", [
    ({"no_such_param": 1}, TypeError, "no_such_param"),
    ({"beta": "five"}, TypeError, "beta"),
    ({"noise_face_size": 2.5}, TypeError, "noise_face_size"),
    ({"roughness_threshold": "often"}, ValueError, "roughness_threshold"),
    ({"tau": -1.0}, ValueError, "tau"),
])
def test_bad_keywords(brick, kwargs, error, word):
    V, F, _, _ = brick
    with pytest.raises(error, match=word):
        sherd.segment(V, F, **kwargs)
    with pytest.raises(error, match=word):
        sherd.prepare(V, F, **kwargs) if word != "tau" else sherd.prepare(V, F).segment(**kwargs)


TRI_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
TRI_F = np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]], dtype=np.int32)


def with_nan(value):
    V = TRI_V.copy()
    V[2, 1] = value
    return V


@pytest.mark.parametrize("V, F, message", [
    (TRI_V[:, :2], TRI_F, r"V must be an \(n, 3\) array, not of shape \(4, 2\)"),
    (TRI_V.ravel(), TRI_F, r"V must be an \(n, 3\) array"),
    (TRI_V.astype(np.int32), TRI_F, "V must be float32 or float64, not int32"),
    (TRI_V, TRI_F.astype(np.float64), "F must be an integer array, not float64"),
    (TRI_V, np.hstack([TRI_F, TRI_F[:, :1]]), r"F must be an \(n, 3\) array"),
    (with_nan(np.nan), TRI_F, "V: vertex 2 has a non-finite coordinate"),
    (with_nan(np.inf), TRI_F, "V: vertex 2 has a non-finite coordinate"),
    (with_nan(1e300), TRI_F, "V: vertex 2 has a coordinate beyond float range"),  # finite in float64 only
    (TRI_V, np.array([[0, 1, 2], [0, 1, 7]]), "F: face 1 uses vertex 7, but there are only 4 vertices"),
    (TRI_V, np.array([[0, 1, -1]]), "F: face 0 uses vertex -1, but there are only 4 vertices"),
    (np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int32), "F: no triangles"),
    (TRI_V, np.array([[0, 0, 1]]), r"F: no triangles \(1 dropped as degenerate\)"),
])
def test_bad_arrays_raise_value_error(V, F, message):
    for call in (sherd.segment, sherd.prepare):
        with pytest.raises(ValueError, match=message):
            call(V, F)


def write_obj(path, V, F):
    """An OBJ of V (every digit of float64) and F."""
    lines = ["v %r %r %r" % tuple(float(c) for c in p) for p in np.asarray(V, dtype=np.float64)]
    lines += ["f %d %d %d" % tuple(t + 1) for t in np.asarray(F)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_bad_array_messages_are_the_clis(tmp_path):
    """The problem after 'V: ' / 'F: ' is the one the CLI prints after the file name."""
    for V, F, array in [(with_nan(np.nan), TRI_F, "V"), (with_nan(1e300), TRI_F, "V"),
                        (TRI_V, np.array([[0, 1, 2], [0, 1, 7]]), "F"), (TRI_V, np.array([[0, 0, 1]]), "F")]:
        ply = write_obj(tmp_path / "bad.obj", V, F)
        out = cli("segment", ply, "-o", tmp_path / "out", "-q")
        assert out.returncode != 0
        problem = out.stderr.strip().split(f"{ply}: ", 1)[1]
        with pytest.raises(ValueError) as error:
            sherd.segment(V, F)
        assert str(error.value) == f"{array}: {problem}"


def test_float32_and_float64_agree(brick):
    V, F, _, _ = brick
    a = sherd.segment(V.astype(np.float32), F.astype(np.uint32))
    b = sherd.segment(V.astype(np.float64), F.astype(np.int64))
    np.testing.assert_array_equal(a.segment, b.segment)
    # Non-contiguous views are read as they are, without a copy first.
    c = sherd.segment(np.asfortranarray(V), F[:, [0, 1, 2]])
    np.testing.assert_array_equal(a.segment, c.segment)


@pytest.mark.parametrize("offset", [1e4, 1e5, 1e6])
def test_far_from_the_origin_gives_the_labels_at_the_origin(brick, offset):
    """float64 positions are re-centred as the readers re-centre a file, so a
    fragment in georeferenced coordinates gets the labels it gets at 0."""
    V, F, _, _ = brick
    near = sherd.segment(V.astype(np.float64), F)
    far_V = V.astype(np.float64) + np.array([offset, -2 * offset, offset / 3])
    far = sherd.segment(far_V, F)
    for name in ("segment", "fracture", "edge"):
        np.testing.assert_array_equal(getattr(far, name), getattr(near, name), err_msg=name)
    assert far.face_count == near.face_count


def test_far_from_the_origin_is_read_and_written_back_exactly(brick, tmp_path):
    V, F, _, _ = brick
    far_V = V.astype(np.float64) + np.array([1e6 + 0.123, 2e6, 1e5])
    V2, F2 = sherd.read(write_obj(tmp_path / "far.obj", far_V, F))
    assert V2.dtype == np.float64
    np.testing.assert_array_equal(V2, far_V)
    np.testing.assert_array_equal(F2, F)
    paths = sherd.write_result(tmp_path / "far", V2, F2, sherd.segment(V2, F2))
    V3, _ = sherd.read(paths[0])
    np.testing.assert_array_equal(V3, far_V)
    # float32 is written as float and comes back as the same floats, not
    # relative to the origin the analysis used.
    far32 = V + np.float32(1e5)
    paths = sherd.write_result(tmp_path / "far32", far32, F, sherd.segment(far32, F))
    V4, _ = sherd.read(paths[0])
    assert V4.dtype == np.float32
    np.testing.assert_array_equal(V4, far32)


def test_gil_is_released(brick):
    V, F, _, _ = brick
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=tick)
    thread.start()
    try:
        start = time.perf_counter()
        prepared = sherd.prepare(V, F)
        for _ in range(3):
            prepared.segment()
        elapsed = time.perf_counter() - start
    finally:
        done.set()
        thread.join()
    during = [t for t in ticks if start <= t <= start + elapsed]
    assert len(during) > 0.2 * elapsed / 0.001 * 0.5, (len(during), elapsed)


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_repeated_calls_do_not_grow_rss():
    V, F, _, _ = sherd.synth(object="pot", vertices=50000, seed=2)
    for _ in range(5):
        r = sherd.segment(V, F)
        _ = r.segment, r.faces, r.lines
    before = rss_bytes()
    for _ in range(25):
        r = sherd.segment(V, F)
        _ = r.segment, r.faces, r.lines
        del r
    growth = rss_bytes() - before
    assert growth < 16 << 20, f"RSS grew by {growth / 2**20:.1f} MiB over 25 calls"


def test_read_and_write_result(brick, tmp_path):
    V, F, _, _ = brick
    ply = write_ply(tmp_path / "frag.ply", V, F)
    V2, F2 = sherd.read(ply)
    np.testing.assert_array_equal(V2, V)
    np.testing.assert_array_equal(F2, F)
    r = sherd.segment(V2, F2)
    paths = sherd.write_result(tmp_path / "frag", V2, F2, r, input=str(ply))
    assert [os.path.basename(p) for p in paths] == ["frag.segmented.ply", "frag.edges.obj", "frag.json"]
    _, _, labels = sherd.read(paths[0], properties=True)
    np.testing.assert_array_equal(labels["segment"], r.segment)
    report = json.loads(open(paths[2]).read())
    assert report["input"] == str(ply) and report["faces"] == json.loads(json.dumps(r.report(V2, F2)["faces"]))
    with pytest.raises(OSError):
        sherd.read(tmp_path / "missing.ply")


def test_evaluate_matches_sherd_eval(brick, tmp_path):
    V, F, gt_facet, gt_fracture = brick
    truth = write_ply(tmp_path / "frag.ply", V, F, gt_facet=gt_facet, gt_fracture=gt_fracture)
    assert cli("segment", truth, "-o", tmp_path / "out", "-q").returncode == 0
    out = cli("eval", truth, tmp_path / "out" / "frag.segmented.ply", "--json", tmp_path / "eval.json")
    assert out.returncode == 0, out.stderr
    expected = json.loads((tmp_path / "eval.json").read_text())["scores"]
    r = sherd.segment(V, F)
    scores = sherd.evaluate(V, F, gt_facet, gt_fracture, r)
    assert scores == pytest.approx(expected)
    assert sherd.evaluate(V, F, gt_facet, gt_fracture, r.segment, r.fracture, r.edge) == scores
    perfect = sherd.evaluate(V, F, gt_facet, gt_fracture, gt_facet, gt_fracture, r.edge)
    assert perfect["adjusted_rand_index"] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="gt_facet"):
        sherd.evaluate(V, F, gt_facet[:-1], gt_fracture, r)


def test_evaluate_tolerance_in_the_meshs_units(brick):
    """edge_tolerance_length is a distance in the mesh's units: 2 ℓ of it
    scores as edge_tolerance 2, a hundredth of ℓ matches fewer points."""
    V, F, gt_facet, gt_fracture = brick
    r = sherd.segment(V, F)
    by_edges = sherd.evaluate(V, F, gt_facet, gt_fracture, r)
    ell = by_edges["mean_edge_length"]
    by_length = sherd.evaluate(V, F, gt_facet, gt_fracture, r, edge_tolerance_length=2 * ell)
    assert by_length == pytest.approx(by_edges)
    tight = sherd.evaluate(V, F, gt_facet, gt_fracture, r, edge_tolerance_length=0.01 * ell)
    assert tight["edge_tolerance"] == pytest.approx(0.01)
    assert tight["edge_recall"] < by_edges["edge_recall"]


@pytest.mark.parametrize("missing, left_out", [
    ("edge", {"edge_points_found", "edge_precision", "edge_recall", "edge_f1", "outline_recall"}),
    ("fracture", {"fracture_balanced_accuracy", "fracture_iou", "fracture_faces_found", "typed_outline_recall"}),
])
def test_evaluate_scores_whatever_the_prediction_carries(brick, missing, left_out):
    """Without edge (or fracture), the other scores are those of the whole
    prediction, and a note says what was left out."""
    V, F, gt_facet, gt_fracture = brick
    r = sherd.segment(V, F)
    whole = sherd.evaluate(V, F, gt_facet, gt_fracture, r.segment, r.fracture, r.edge)
    given = {"fracture": r.fracture, "edge": r.edge}
    del given[missing]
    partial = sherd.evaluate(V, F, gt_facet, gt_fracture, r.segment, **given)
    notes = partial.pop("notes")
    assert len(notes) == 1 and f"vertex property '{missing}'" in notes[0]
    assert "notes" not in whole
    assert set(whole) - set(partial) == left_out
    assert partial == {key: whole[key] for key in partial}



def test_unreadable_paths_raise_os_error_naming_them(tmp_path):
    """A missing file, a folder and a link loop: OSError with the path and
    the problem, as the CLI's line (no other exception type leaks out)."""
    (tmp_path / "folder.ply").mkdir()
    loop = tmp_path / "loop.ply"
    loop.symlink_to(loop)
    for path, problem in [(tmp_path / "missing.ply", "No such file"), (tmp_path / "folder.ply", "cannot read"),
                          (loop, "Too many levels of symbolic links")]:
        with pytest.raises(OSError, match=problem) as error:
            sherd.read(path)
        assert str(error.value).startswith(f"{path}: ")
