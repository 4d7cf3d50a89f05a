"""Fixtures of the `import choreo` tests (docs/python.md): the module from the build tree
(PYTHONPATH, set by ctest), the `choreo` binary the tests compare against (CHOREO_BINARY), and
../shared (CHOREO_SHARED, or beside the repository root)."""
import os
import pathlib
import subprocess
import threading

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def shared_dir():
    given = os.environ.get("CHOREO_SHARED")
    folder = pathlib.Path(given) if given else REPO.parent / "shared"
    return folder if folder.is_dir() else None


def need_shared():
    """../shared, or a skip that says how to provide it (a failure under CI=true)."""
    folder = shared_dir()
    if folder is None:
        message = "../shared not found (set CHOREO_SHARED to the shared folder)"
        if os.environ.get("CI") == "true":
            pytest.fail(message + "; under CI=true a skip is a failure")
        pytest.skip(message)
    return folder


@pytest.fixture(scope="session")
def in_threads():
    """Runs work(i) for i in range(n), each on its own Python thread, all at once; the results."""

    def run(work, n):
        results = [None] * n

        def one(i):
            results[i] = work(i)

        workers = [threading.Thread(target=one, args=(i,)) for i in range(n)]
        for w in workers:
            w.start()
        for w in workers:
            w.join()
        return results

    return run


@pytest.fixture(scope="session")
def shared():
    return need_shared()


@pytest.fixture(scope="session")
def choreo_binary():
    path = os.environ.get("CHOREO_BINARY", str(REPO / "build" / "choreo"))
    if not os.access(path, os.X_OK):
        pytest.fail(f"{path}: the choreo binary is missing (set CHOREO_BINARY)")
    return path


@pytest.fixture(scope="session")
def run_cli(choreo_binary):
    """Runs `choreo ARGS...` and returns its stdout; a non-zero exit fails the test."""

    def run(*args):
        done = subprocess.run([choreo_binary, *map(str, args)], capture_output=True, text=True,
                              timeout=300)
        assert done.returncode == 0, f"choreo {' '.join(map(str, args))}: {done.stderr}"
        return done.stdout

    return run
