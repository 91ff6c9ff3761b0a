import os
import subprocess
import sys
from types import SimpleNamespace

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("MPLBACKEND", "Agg")
# nbval's kernels have no front end, also when the tests run inside JupyterLab (hexlib.explorer asks this).
os.environ.pop("JPY_SESSION_NAME", None)


@pytest.fixture(scope="session")
def smoke_reproduce(tmp_path_factory):
    """One ``reproduce`` of every notebook at the smoke budget, as the command line runs it.

    Executed notebooks and the report go to ``smoke/`` of a temporary build folder; results go to build/smoke/ as
    for any smoke run. It runs in a child process that inherits this session's ``MPLBACKEND=Agg``
    (set above), the setting that once emptied the report of its figures. Returns the build folder,
    the exit code, what the command printed and the profile it ran.
    """
    build = tmp_path_factory.mktemp("reproduce") / "build"
    profile = "authors"  # the quick path: one profile
    code = ("import sys; from hexlib.reproduce import reproduce; "
            "sys.exit(reproduce('smoke', build_dir=sys.argv[1], profile=sys.argv[2]))")
    proc = subprocess.run([sys.executable, "-c", code, str(build), profile], capture_output=True, text=True)
    return SimpleNamespace(build=build, returncode=proc.returncode, stdout=proc.stdout, stderr=proc.stderr,
                           profile=profile)


REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _data_status() -> str:
    """What git says of the committed results (data/), or "" outside a git checkout."""
    try:
        return subprocess.run(["git", "status", "--porcelain", "--", "data"], cwd=REPO, capture_output=True,
                              text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return ""


@pytest.fixture(scope="session", autouse=True)
def the_committed_results_are_left_alone():
    """No test writes into data/: the session fails at its end if git sees data/ change."""
    before = _data_status()
    yield
    after = _data_status()
    assert after == before, f"a test changed the committed results:\n{after}"
