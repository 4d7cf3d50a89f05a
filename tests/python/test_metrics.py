"""choreo.metrics: the Bailando / AIST++ reference values of ../shared/refs/motion to 1e-4,
`choreo eval --json` for the same motions, and bad input."""
import json

import h5py
import numpy as np
import pytest

import choreo
import choreo.metrics as metrics
from choreo.metrics import beat_align, fid

TOLERANCE = 1e-4


def motions(shared):
    folder = shared / "data" / "motions"
    return sorted(folder.glob("aistpp/*.pkl")) + [folder / "other" / "softcat_sample.pkl"]


@pytest.fixture(scope="module")
def refs(shared):
    with h5py.File(shared / "refs" / "motion" / "motion_refs.h5", "r") as f:
        yield f


def zero_start(joints):
    return joints - joints[0:1, 0:1, :]


def test_features_and_beats_match_the_references(shared, refs):
    for path in motions(shared):
        ref = refs[path.stem]
        m = choreo.load_motion(path)
        joints = m.joints()
        kinetic = metrics.kinetic_features(m)
        assert kinetic.shape == (72,) and kinetic.dtype == np.float64
        np.testing.assert_allclose(kinetic, ref["kinetic_features_f64"][()], rtol=TOLERANCE)
        np.testing.assert_allclose(kinetic, ref["kinetic_features"][()], rtol=TOLERANCE)
        np.testing.assert_allclose(metrics.kinetic_features(zero_start(joints)),
                                   ref["kinetic_features_zero_start_f64"][()], rtol=TOLERANCE)
        np.testing.assert_allclose(metrics.kinetic_features(zero_start(joints), mode="corrected"),
                                   ref["kinetic_features_fixed_zero_start"][()], rtol=TOLERANCE)
        geometric = metrics.geometric_features(joints)
        assert geometric.shape == (32,)
        np.testing.assert_allclose(geometric, ref["geometric_features"][()], atol=TOLERANCE)
        np.testing.assert_array_equal(metrics.kinematic_beats(m), ref["kinematic_beats"][()])
        music = np.arange(15, m.frames - 1, 30)
        assert beat_align(music, metrics.kinematic_beats(joints)) == pytest.approx(
            ref.attrs["beat_align_grid120bpm"], abs=TOLERANCE)
    assert refs.attrs["beat_align_ref"] == pytest.approx(refs[motions(shared)[0].stem].attrs[
        "beat_align_grid120bpm"], abs=1e-12)


def test_fid_matches_bailando(refs):
    inputs = refs["fid_inputs"]
    for kind in ("k", "g"):
        value = fid(inputs[f"gen_norm_{kind}"][()], inputs[f"gt_norm_{kind}"][()])
        assert value == pytest.approx(refs.attrs[f"fid_{kind}"], rel=TOLERANCE)
        assert value == pytest.approx(refs.attrs[f"fid_{kind}_eig_noeps"], abs=TOLERANCE)


def test_evaluate_equals_choreo_eval_and_bailando(shared, refs, run_cli, tmp_path):
    files = motions(shared)
    gen = [files[i] for i in range(3)]
    out = tmp_path / "eval.json"
    run_cli("eval", "--pred", *gen, "--gt", *files, "--json", out, "-q")
    cli = json.loads(out.read_text())
    report = metrics.evaluate([str(p) for p in gen], files, threads=2)
    assert report == cli
    assert report["fid_k"] == pytest.approx(refs.attrs["fid_k"], rel=TOLERANCE)
    assert report["fid_g"] == pytest.approx(refs.attrs["fid_g"], rel=TOLERANCE)
    assert report["dist_k"] == pytest.approx(refs.attrs["dist_k_gen"], rel=TOLERANCE)
    assert report["dist_g_gt"] == pytest.approx(refs.attrs["dist_g_gt"], rel=TOLERANCE)
    corrected = metrics.evaluate(gen, files, mode="corrected")
    assert corrected["mode"] == "corrected" and corrected["fid_k"] != report["fid_k"]
    calls = []
    metrics.evaluate(gen, files, progress=lambda phase, done, total: calls.append(total))
    assert calls

    def stop(phase, done, total):
        raise KeyboardInterrupt("stop")

    with pytest.raises(KeyboardInterrupt):  # raised when the evaluation returns
        metrics.evaluate(gen, files, progress=stop)


def test_bad_input_raises_the_right_exception(tmp_path):
    joints = np.zeros((10, 24, 3))
    with pytest.raises(choreo.UsageError, match=r"\(N, 24, 3\)"):
        metrics.kinetic_features(np.zeros((10, 23, 3)))
    with pytest.raises(choreo.InvalidInputError, match="kinetic features"):
        metrics.kinetic_features(joints[:2])
    with pytest.raises(choreo.UsageError, match="published"):
        metrics.kinetic_features(joints, mode="fixed")
    nan = joints.copy()
    nan[3, 4, 1] = np.nan
    with pytest.raises(choreo.InvalidInputError):
        metrics.geometric_features(nan)
    with pytest.raises(choreo.InvalidInputError):
        metrics.kinematic_beats(joints[:1])
    with pytest.raises(choreo.InvalidInputError):
        beat_align([], [3, 4])
    with pytest.raises(choreo.UsageError, match="sigma"):
        beat_align([3], [3], sigma=0)
    with pytest.raises(choreo.InvalidInputError):
        fid(np.zeros((1, 4)), np.zeros((3, 4)))
    with pytest.raises(choreo.UsageError, match="2-D"):
        fid(np.zeros(4), np.zeros((3, 4)))
    with pytest.raises(choreo.Error):
        metrics.evaluate(tmp_path / "none", tmp_path / "none")
    with pytest.raises(choreo.UsageError):
        metrics.evaluate(tmp_path, tmp_path, mode="best")
