"""choreo.index and choreo.Database: the database `choreo index` builds, `choreo info --json`, the
dance and provenance `choreo generate` writes, on a small corpus `choreo synth` makes (so these
tests never skip), and bad input."""
import json
from pathlib import Path

import numpy as np
import pytest

import choreo


@pytest.fixture(scope="module")
def corpus(run_cli, tmp_path_factory):
    folder = tmp_path_factory.mktemp("corpus")
    run_cli("synth", "-o", folder, "--songs", 3, "--dances-per-song", 2, "--seconds", 8, "-q")
    return folder


@pytest.fixture(scope="module")
def databases(corpus, run_cli, tmp_path_factory):
    """The same corpus indexed by the CLI and by Python, with the same settings."""
    root = tmp_path_factory.mktemp("db")
    cli, mine = root / "cli", root / "python"
    run_cli("index", corpus, "-o", cli, "--clusters", 12, "--pca", 8, "--seed", 3, "-j", 2, "-q")
    phases = []
    summary = choreo.index(corpus, mine, clusters=12, pca=8, seed=3, threads=2,
                           progress=lambda phase, done, total: phases.append((phase, done, total)))
    return cli, mine, summary, phases


def test_index_writes_the_cli_database(databases, run_cli):
    cli, mine, summary, phases = databases
    assert summary["tracks"] == 6 and summary["music"] == 3 and summary["problems"] == []
    assert summary["segments"] > 0 and summary["shards"] >= 1
    assert {p for p, _, _ in phases} and all(done <= total for _, done, total in phases)
    shards = sorted(p.name for p in cli.glob("shard-*.h5"))
    assert shards == sorted(p.name for p in mine.glob("shard-*.h5"))
    for name in shards:
        assert (cli / name).read_bytes() == (mine / name).read_bytes(), name
    info = choreo.Database(mine).info()
    assert info == json.loads(run_cli("info", mine, "--json"))
    assert info["tracks"] == 6 and info["clusters"] == 12 and info["pca_dim"] == 8


def beside(path):
    """The provenance file the CLI writes beside a dance: OUT.<ext>.provenance.json."""
    return Path(str(path) + ".provenance.json")


def test_generate_equals_choreo_generate(corpus, databases, run_cli, tmp_path):
    cli_db, mine, _, _ = databases
    song = sorted((corpus / "music").glob("*.wav"))[0]
    cli_out = tmp_path / "cli.bvh"
    run_cli("generate", mine, song, "-o", cli_out, "--seed", 4, "--lambda", 0.5,
            "--half-time-accent", 0.3, "-q")
    db = choreo.Database(mine)
    out = tmp_path / "python.bvh"
    dance, provenance = db.generate(song, output=out, seed=4, lambda_=0.5, half_time_accent=0.3,
                                    threads=1)
    assert provenance["settings"]["half_time_accent"] == 0.3
    assert out.read_bytes() == cli_out.read_bytes()
    cli_provenance = json.loads(beside(cli_out).read_text())
    assert cli_provenance.pop("output") == str(cli_out)
    # The file beside a dance also records the dance file's size and checksum.
    assert cli_provenance.pop("output_file")["bytes"] == cli_out.stat().st_size
    assert provenance.pop("output") == str(out)
    assert provenance == cli_provenance
    written = json.loads(beside(out).read_text())
    assert written["output"] == str(out)
    assert written["output_file"] == json.loads(beside(cli_out).read_text())["output_file"]
    assert isinstance(dance, choreo.Motion) and dance.fps == 60.0
    np.testing.assert_allclose(dance.joints(), choreo.load_motion(out).joints(), atol=1e-4)
    assert dance.frames == provenance["frames"]

    # Without an output: the same dance in memory; the paper's method is another one.
    again, again_provenance = db.generate(song, seed=4, lambda_=0.5, half_time_accent=0.3)
    np.testing.assert_array_equal(again.quaternions, dance.quaternions)
    assert again_provenance["segments"] == provenance["segments"]
    paper, paper_provenance = db.generate(song, paper=True, seam="blend", blend=False)
    assert paper_provenance["settings"] != provenance["settings"]
    assert paper.frames == dance.frames


def test_generate_from_threads_gives_the_serial_dance(corpus, databases, in_threads):
    db = choreo.Database(databases[1], retriever="exact")
    songs = sorted((corpus / "music").glob("*.wav"))
    serial = [db.generate(s, seed=1)[0].quaternions for s in songs]
    results = in_threads(lambda i: db.generate(songs[i], seed=1)[0].quaternions, len(songs))
    for i, q in enumerate(results):
        np.testing.assert_array_equal(q, serial[i])


def test_bad_input_raises_the_right_exception(corpus, databases, tmp_path):
    mine = databases[1]
    song = sorted((corpus / "music").glob("*.wav"))[0]
    db = choreo.Database(mine)
    with pytest.raises(choreo.UsageError, match="unknown setting 'lamda'"):
        db.generate(song, lamda=0.5)
    with pytest.raises(choreo.UsageError, match="--n-music must be >= 1"):
        db.generate(song, n_music=0)
    with pytest.raises(choreo.UsageError, match="n_music has the wrong type"):
        db.generate(song, n_music="two")
    with pytest.raises(choreo.UsageError, match="seam must be"):
        db.generate(song, seam="cut")
    with pytest.raises(choreo.UsageError, match="must be a .bvh"):
        db.generate(song, output=tmp_path / "dance.txt")
    with pytest.raises(choreo.NotFoundError):
        db.generate(tmp_path / "missing.wav")
    with pytest.raises(choreo.UsageError, match="threads must be >= 0"):
        db.generate(song, threads=-1)
    with pytest.raises(choreo.UsageError, match="retriever must be"):
        choreo.Database(mine, retriever="fast")
    with pytest.raises(choreo.Error) as not_a_database:
        choreo.Database(tmp_path)
    assert isinstance(not_a_database.value, (OSError, ValueError))
    with pytest.raises(choreo.UsageError, match="--clusters"):
        choreo.index(corpus, tmp_path / "db", clusters=1)
    with pytest.raises(choreo.UsageError, match="split must be"):
        choreo.index(corpus, tmp_path / "db", split="most")
    with pytest.raises(choreo.UsageError, match="unknown setting 'cluster'"):
        choreo.index(corpus, tmp_path / "db", cluster=8)
    with pytest.raises(choreo.Error):
        choreo.index(tmp_path / "no-corpus", tmp_path / "db")

    def stop(phase, done, total):
        raise KeyboardInterrupt("stop")

    with pytest.raises(KeyboardInterrupt):
        choreo.index(corpus, tmp_path / "db2", clusters=12, pca=8, progress=stop)
