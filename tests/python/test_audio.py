"""choreo.analyze and choreo.music_features: the CLI's analysis file, librosa's references at the
C++ tests' tolerances (tests/core/audio_analysis_test.cpp), threads, and bad input."""

import h5py
import numpy as np
import pytest

import choreo

DATASETS = {  # name: (dtype, rows or None for 1-D)
    "melspec_db": (np.float32, 128), "mfcc": (np.float32, 20), "onset_env": (np.float32, None),
    "onset_peaks": (np.int64, None), "chroma_cens": (np.float32, 12), "tempo": (np.float64, None),
    "beats": (np.int64, None), "beats_default": (np.int64, None),
    "audio_resampled": (np.float32, None),
}


def click_track(sr, seconds, period):
    """Clicks (10 ms of 1 kHz) every `period` seconds from 0.5 s."""
    y = np.zeros(int(sr * seconds), np.float32)
    click = (0.5 * np.sin(2 * np.pi * 1000 * np.arange(int(0.01 * sr)) / sr)).astype(np.float32)
    for t in np.arange(0.5, seconds, period):
        start = int(t * sr)
        y[start:start + len(click)] = click[:len(y) - start]
    return y


def f1(detected, truth, tolerance):
    """F1 with each true event matched to at most one detection within `tolerance` frames."""
    if len(detected) == 0 and len(truth) == 0:
        return 1.0
    if len(detected) == 0 or len(truth) == 0:
        return 0.0
    pairs = sorted((abs(int(d) - int(t)), i, j) for i, d in enumerate(detected)
                   for j, t in enumerate(truth) if abs(int(d) - int(t)) <= tolerance)
    used_d, used_t, hits = set(), set(), 0
    for _, i, j in pairs:
        if i not in used_d and j not in used_t:
            used_d.add(i)
            used_t.add(j)
            hits += 1
    if hits == 0:
        return 0.0
    precision, recall = hits / len(detected), hits / len(truth)
    return 2 * precision * recall / (precision + recall)


def column_cosine(a, b):
    dot, aa, bb = (a * b).sum(0), (a * a).sum(0), (b * b).sum(0)
    c = np.where((aa == 0) & (bb == 0), 1.0, np.where((aa == 0) | (bb == 0), 0.0,
                                                       dot / np.sqrt(np.maximum(aa * bb, 1e-300))))
    return c.mean(), c.min()


def test_file_analysis_equals_the_cli_file(shared, run_cli, tmp_path):
    song = shared / "data" / "music" / "vibe_ace_30s.flac"
    for fps in (60, 30):
        out = tmp_path / f"cli{fps}.h5"
        run_cli("analyze", song, "-o", out, "--fps", fps, "-q")
        got = choreo.analyze(song, fps=fps)
        with h5py.File(out, "r") as f:
            for name, (dtype, rows) in DATASETS.items():
                array = got[name]
                assert array.dtype == dtype, name
                assert array.flags["C_CONTIGUOUS"], name
                assert array.shape == f[name].shape, name
                if rows:
                    assert array.shape[0] == rows, name
                np.testing.assert_array_equal(array, f[name][()], err_msg=name)
            assert got["estimated_tuning"] == f["chroma_cens"].attrs["estimated_tuning"]
            assert got["beats_tempo"] == f["beats"].attrs["returned_tempo"]
            assert got["beats_default_tempo"] == f["beats_default"].attrs["returned_tempo"]
            assert got["sr"] == f.attrs["sr"] == fps * 512
            assert got["duration_s"] == f.attrs["duration_s"]


def test_arrays_match_librosa_within_the_cpp_tolerances(shared):
    paths = sorted((shared / "refs" / "librosa").glob("*.h5"))
    assert len(paths) >= 20
    same_tempo = identical_beats = 0
    for path in paths:
        with h5py.File(path, "r") as f:
            ref = {name: f[name][()] for name in DATASETS}
            fps = float(f.attrs["fps"])
        a = choreo.analyze(ref["audio_resampled"], sr=fps * 512, fps=fps)
        assert a["onset_env"].shape == ref["onset_env"].shape, path.name
        mel, top = ref["melspec_db"], ref["melspec_db"].max()
        loud = mel >= top - 60
        assert np.abs(a["melspec_db"][loud] - mel[loud]).max() <= 0.01, path.name
        assert np.abs(a["mfcc"] - ref["mfcc"]).max() <= 0.01, path.name
        assert np.abs(a["onset_env"] - ref["onset_env"]).max() <= 1e-3 * ref["onset_env"].max()
        assert f1(a["onset_peaks"], ref["onset_peaks"], 0) >= 0.99, path.name
        lag_ref, lag = 60 * fps / ref["tempo"][0], 60 * fps / a["tempo"][0]
        assert abs(lag - lag_ref) <= 1 + 1e-9, path.name
        same_tempo += a["tempo"][0] == ref["tempo"][0]
        assert f1(a["beats"], ref["beats"], 1) >= 0.98, path.name
        assert f1(a["beats_default"], ref["beats_default"], 1) >= 0.98, path.name
        identical_beats += (np.array_equal(a["beats"], ref["beats"]) and
                            np.array_equal(a["beats_default"], ref["beats_default"]))
        mean, low = column_cosine(ref["chroma_cens"].astype(np.float64),
                                  a["chroma_cens"].astype(np.float64))
        assert mean >= 0.99 and low >= 0.97, path.name
    assert same_tempo * 100 >= 95 * len(paths)
    assert identical_beats * 2 > len(paths)


def test_music_features_are_the_papers_34_columns():
    sr = 60 * 512
    y = click_track(sr, 12.0, 0.5)
    a = choreo.analyze(y, sr=sr)
    features, beats = choreo.music_features(y, sr=sr)
    frames = 1 + len(y) // 512
    assert features.shape == (frames, 34) and features.dtype == np.float32
    assert features.flags["C_CONTIGUOUS"]
    np.testing.assert_array_equal(features[:, 0], a["onset_env"])
    np.testing.assert_array_equal(features[:, 1:21], a["mfcc"].T)
    np.testing.assert_array_equal(features[:, 21:33], a["chroma_cens"].T)
    peaks = np.zeros(frames, np.float32)
    peaks[a["onset_peaks"]] = 1
    np.testing.assert_array_equal(features[:, 33], peaks)
    np.testing.assert_array_equal(beats, a["beats_default"])
    assert beats.dtype == np.int64 and len(beats) >= 20
    # Clicks every 0.5 s: beats 30 frames apart at 120 BPM, within a frame of a click.
    assert a["tempo"][0] == 120.0
    offset = (beats - 30) % 30
    assert np.all(np.minimum(offset, 30 - offset) <= 1)


def test_an_array_at_the_analysis_rate_is_analysed_as_given_others_are_resampled(shared):
    song = shared / "data" / "music" / "click_120bpm_pad.wav"
    whole = choreo.analyze(song)
    native = choreo.analyze(whole["audio_resampled"], sr=30720)
    for name in DATASETS:
        np.testing.assert_array_equal(native[name], whole[name], err_msg=name)
    # 44.1 kHz clicks come out at 30720 Hz, ceil(n * 30720 / 44100) samples, beats on the clicks.
    y = click_track(44100, 8.0, 0.5)
    up = choreo.analyze(y, sr=44100)
    assert len(up["audio_resampled"]) == -(-len(y) * 30720 // 44100)
    assert up["tempo"][0] == 120.0


def test_settings_change_the_analysis():
    sr = 60 * 512
    y = click_track(sr, 12.0, 1 / 3)  # 180 BPM
    fast = choreo.analyze(y, sr=sr, start_bpm=180)
    slow = choreo.analyze(y, sr=sr, start_bpm=90)
    assert fast["tempo"][0] == 180.0 and slow["tempo"][0] == 90.0
    assert len(slow["beats_default"]) < len(fast["beats_default"])
    fixed = choreo.analyze(y, sr=sr, bpm=90)
    assert fixed["beats_default_tempo"] == pytest.approx(90.0, rel=0.05)
    lib = choreo.analyze(y, sr=sr, cqt="librosa")["chroma_cens"].astype(np.float64)
    assert column_cosine(lib, fast["chroma_cens"].astype(np.float64))[0] >= 0.99
    thirty = choreo.analyze(click_track(30 * 512, 6.0, 0.5), sr=30 * 512, fps=30)
    assert thirty["sr"] == 15360 and thirty["mfcc"].shape[1] == 1 + int(6.0 * 15360) // 512


def test_threads_analyse_concurrently_with_the_serial_result(in_threads):
    sr = 60 * 512
    tracks = [click_track(sr, 6.0, p) for p in (0.5, 0.45, 0.4, 0.6)]
    serial = [choreo.music_features(y, sr=sr)[0] for y in tracks]
    results = in_threads(lambda i: choreo.music_features(tracks[i], sr=sr)[0], len(tracks))
    for i, features in enumerate(results):
        np.testing.assert_array_equal(features, serial[i])


def test_bad_input_raises_the_right_exception(tmp_path):
    sr = 60 * 512
    y = np.full(5000, 0.1, np.float32)
    with pytest.raises(choreo.NotFoundError, match="no such file") as missing:
        choreo.analyze(tmp_path / "missing.wav")
    assert isinstance(missing.value, FileNotFoundError) and isinstance(missing.value, choreo.Error)
    not_audio = tmp_path / "notes.wav"
    not_audio.write_text("not audio")
    with pytest.raises(choreo.FormatError, match="notes.wav: cannot decode audio"):
        choreo.analyze(not_audio)
    with pytest.raises(ValueError, match="is a folder"):
        choreo.analyze(tmp_path)
    y[1234] = np.nan
    with pytest.raises(choreo.InvalidInputError, match="sample 1234 is NaN"):
        choreo.analyze(y, sr=sr)
    y[1234] = np.inf
    with pytest.raises(ValueError, match="infinite"):
        choreo.music_features(y, sr=sr)
    with pytest.raises(choreo.InvalidInputError, match="no samples"):
        choreo.analyze(np.zeros(0, np.float32), sr=sr)
    with pytest.raises(choreo.UsageError, match="sr: give the sample rate"):
        choreo.analyze(np.zeros(100, np.float32))
    with pytest.raises(choreo.UsageError, match="1-D"):
        choreo.analyze(np.zeros((2, 100), np.float32), sr=sr)
    with pytest.raises(choreo.InvalidInputError, match="out of range"):
        choreo.analyze(np.zeros(100, np.float32), sr=10)
    with pytest.raises(choreo.UsageError, match="fps must be 60 or 30"):
        choreo.analyze(np.zeros(100, np.float32), sr=sr, fps=45)
    with pytest.raises(choreo.UsageError, match="start_bpm must be positive"):
        choreo.analyze(np.zeros(100, np.float32), sr=sr, start_bpm=-5)
    with pytest.raises(choreo.UsageError, match="unknown CQT algorithm 'octaves'"):
        choreo.analyze(np.zeros(100, np.float32), sr=sr, cqt="octaves")
    with pytest.raises(choreo.UsageError, match="sr applies to an array"):
        choreo.analyze(tmp_path / "x.wav", sr=sr)
    with pytest.raises(TypeError):
        choreo.analyze(np.zeros(100, np.float32), sr="fast")
