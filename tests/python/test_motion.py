"""choreo.Motion, load_motion and save_motion: the files `choreo convert` writes, the Bailando
reference poses and FK joints of ../shared/refs/motion, round trips, and bad input."""
import pickle

import h5py
import numpy as np
import pytest

import choreo

FORMATS = ("pkl", "npz", "bvh", "h5")


def aist_pickles(shared):
    return sorted((shared / "data" / "motions" / "aistpp").glob("*.pkl"))


def test_poses_trans_and_joints_match_the_references(shared):
    with h5py.File(shared / "refs" / "motion" / "motion_refs.h5", "r") as refs:
        files = aist_pickles(shared) + [shared / "data" / "motions" / "other" / "softcat_sample.pkl"]
        for path in files:
            ref = refs[path.stem]
            m = choreo.load_motion(path)
            assert m.fps == 60.0 and len(m) == m.frames == ref.attrs["n_frames"]
            assert m.duration == pytest.approx(m.frames / 60.0)
            poses, trans, joints = m.poses, m.trans, m.joints()
            assert poses.shape == (m.frames, 24, 3) and trans.shape == (m.frames, 3)
            assert joints.shape == (m.frames, 24, 3) and joints.dtype == np.float64
            assert joints.flags["C_CONTIGUOUS"]
            np.testing.assert_allclose(trans, ref["trans"][()], atol=1e-6)
            # Axis-angle comes back with angles in [0, pi]: compare the rotations as quaternions.
            q, q_ref = m.quaternions, ref["quat"][()]
            assert np.abs(np.abs((q * q_ref).sum(-1)) - 1).max() < 1e-6
            np.testing.assert_allclose(joints, ref["joints"][()], atol=1e-4)


def _names(group):
    names = []
    group.visit(names.append)
    return names


@pytest.mark.parametrize("extension", FORMATS)
def test_saved_files_equal_the_cli_conversion(shared, run_cli, tmp_path, extension):
    source = aist_pickles(shared)[0]
    cli = tmp_path / f"cli.{extension}"
    run_cli("convert", source, cli, "-q")
    mine = tmp_path / f"python.{extension}"
    attributes = {}
    if extension == "h5":
        with h5py.File(cli, "r") as f:
            attributes = {k: str(v.decode() if isinstance(v, bytes) else v)
                          for k, v in f.attrs.items() if k in ("source", "converted_by")}
        assert set(attributes) == {"source", "converted_by"}
    choreo.save_motion(choreo.load_motion(source), mine, attributes=attributes)
    if extension == "h5":
        with h5py.File(cli, "r") as a, h5py.File(mine, "r") as b:
            names = []
            a.visit(names.append)
            assert names and sorted(names) == sorted(_names(b))
            for name in names:
                assert dict(a[name].attrs) == dict(b[name].attrs), name
                if isinstance(a[name], h5py.Dataset):
                    np.testing.assert_array_equal(a[name][()], b[name][()], err_msg=name)
            assert dict(a.attrs) == dict(b.attrs)
    else:
        assert mine.read_bytes() == cli.read_bytes()


@pytest.mark.parametrize("extension", FORMATS)
def test_a_motion_made_from_arrays_survives_every_format(tmp_path, extension):
    rng = np.random.default_rng(7)
    frames = 90
    poses = rng.normal(scale=0.4, size=(frames, 24, 3))
    trans = np.cumsum(rng.normal(scale=0.01, size=(frames, 3)), axis=0) + [0, 0.9, 0]
    m = choreo.Motion(poses, trans, fps=60)
    assert repr(m) == "<choreo.Motion 90 frames at 60.0 fps>"
    np.testing.assert_allclose(choreo.Motion(poses.reshape(frames, 72), trans).joints(),
                               m.joints())
    path = tmp_path / f"m.{extension}"
    choreo.save_motion(m, path)
    back = choreo.load_motion(path)
    assert back.frames == frames and back.fps == 60.0
    tolerance = 1e-4 if extension == "bvh" else 1e-6  # BVH stores degrees as text
    np.testing.assert_allclose(back.joints(), m.joints(), atol=tolerance)
    if extension == "pkl":
        with open(path, "rb") as f:
            data = pickle.load(f)
        np.testing.assert_allclose(data["smpl_poses"].reshape(frames, 24, 3), m.poses, atol=1e-6)


def test_resample_changes_the_frame_rate_as_convert_does(shared, run_cli, tmp_path):
    source = aist_pickles(shared)[0]
    cli = tmp_path / "cli30.npz"
    run_cli("convert", source, cli, "--fps", 30, "-q")
    m = choreo.load_motion(source).resample(30)
    assert m.fps == 30.0 and m.frames == choreo.load_motion(cli, fps=30).frames
    mine = tmp_path / "python30.npz"
    choreo.save_motion(m, mine)
    assert mine.read_bytes() == cli.read_bytes()


def test_bad_input_raises_the_right_exception(tmp_path):
    with pytest.raises(choreo.NotFoundError) as missing:
        choreo.load_motion(tmp_path / "missing.pkl")
    assert isinstance(missing.value, OSError) and "missing.pkl" in str(missing.value)
    broken = tmp_path / "broken.pkl"
    broken.write_bytes(b"not a pickle")
    with pytest.raises(choreo.FormatError, match="broken.pkl"):
        choreo.load_motion(broken)
    notes = tmp_path / "notes.txt"
    notes.write_text("x")
    with pytest.raises(choreo.FormatError, match="unsupported"):
        choreo.load_motion(notes)
    m = choreo.Motion(np.zeros((4, 24, 3)), np.zeros((4, 3)))
    with pytest.raises(choreo.UsageError, match="unsupported output extension"):
        choreo.save_motion(m, tmp_path / "dance.txt")
    with pytest.raises(choreo.UsageError, match=r"poses must have shape \(N, 24, 3\)"):
        choreo.Motion(np.zeros((4, 23, 3)), np.zeros((4, 3)))
    with pytest.raises(choreo.UsageError, match="poses has 4 frames, trans 5"):
        choreo.Motion(np.zeros((4, 24, 3)), np.zeros((5, 3)))
    bad = np.zeros((4, 24, 3))
    bad[2, 5, 1] = np.nan
    with pytest.raises(choreo.InvalidInputError, match="Motion"):
        choreo.Motion(bad, np.zeros((4, 3)))
    with pytest.raises(ValueError, match="frame rate must be positive"):
        choreo.Motion(np.zeros((4, 24, 3)), np.zeros((4, 3)), fps=0)
    with pytest.raises(ValueError, match="fps must be positive"):
        m.resample(-1)
