"""Shared fixtures: the repository's frozen known answers and the teagen binary."""

import os
import subprocess
from pathlib import Path

import pytest

# python/tests -> the repository root (an sdist carries the vectors under _csrc/).
HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
if not (ROOT / "tests" / "kat" / "vectors.txt").is_file():
    ROOT = HERE.parent / "_csrc"
KAT = ROOT / "tests" / "kat" / "vectors.txt"


def kat(tag):
    """The fields after `tag` of every line of tests/kat/vectors.txt that starts with it."""
    rows = []
    with open(KAT) as f:
        for line in f:
            parts = line.split()
            if parts and parts[0] == tag:
                rows.append(parts[1:])
    assert rows, "no %r vectors in %s" % (tag, KAT)
    return rows


def teagen_path():
    """$TN_TEAGEN, else cli/teagen of the repository."""
    env = os.environ.get("TN_TEAGEN")
    return Path(env) if env else ROOT / "cli" / "teagen"


@pytest.fixture(scope="session")
def teagen():
    """Run teagen with arguments; returns its stdout as bytes. Skips when teagen is not built."""
    path = teagen_path()
    if not (path.is_file() and os.access(path, os.X_OK)):
        pytest.skip("teagen not built at %s (make builds it; TN_TEAGEN names another)" % path)

    def run(*args):
        r = subprocess.run([str(path), *map(str, args)], capture_output=True, check=False)
        assert r.returncode == 0, "teagen %s: %s" % (" ".join(map(str, args)), r.stderr.decode())
        return r.stdout
    return run
