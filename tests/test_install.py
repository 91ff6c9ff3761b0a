"""The project as others install it: a wheel built offline by the locked backend, installed without the
clone, its metadata (version, SPDX license, citation) defined once, and ``make lab`` as root."""
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest
import yaml

import hexlib

ROOT = Path(hexlib.__file__).resolve().parents[1]
PAPER = "Learning Locomotion Primitives from Contextual Bayesian Optimization"


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """A wheel of a copy of the sources (so the clone gets no build/ or egg-info), and pip's output."""
    src, out = tmp_path_factory.mktemp("src"), tmp_path_factory.mktemp("dist")
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy(ROOT / name, src / name)
    shutil.copytree(ROOT / "hexlib", src / "hexlib", ignore=shutil.ignore_patterns("__pycache__"))
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index",
                           "-w", str(out), str(src)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    (path,) = out.glob("hexlib-*.whl")
    return path, proc.stdout + proc.stderr


def test_the_locked_backend_builds_hexlib_without_a_deprecation(wheel):
    _, output = wheel
    assert "Deprecat" not in output and "BuildBackendWarning" not in output, output


def test_the_wheel_carries_the_maze_layout_the_license_and_the_one_version(wheel):
    path, _ = wheel
    with zipfile.ZipFile(path) as z:
        names = z.namelist()
        meta = z.read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode()
    assert "hexlib/robot/mazes/paper.json" in names and "hexlib/robot/assets/hexapod.xml" in names
    assert any(n.endswith("licenses/LICENSE") for n in names)
    assert re.search(r"^License-Expression: MIT$", meta, re.M)
    assert re.search(rf"^Version: {re.escape(hexlib.__version__)}$", meta, re.M)


def test_installed_without_the_clone_it_finds_its_maze_and_refuses_to_reproduce(wheel, tmp_path):
    path, _ = wheel
    site = tmp_path / "site-packages"
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-index", "--target",
                    str(site), str(path)], check=True, capture_output=True)
    env = {**os.environ, "PYTHONPATH": str(site)}
    probe = ("import hexlib; from hexlib.robot.scene import DEFAULT_MAZE, load_maze; "
             "print(hexlib.__file__); print(len(load_maze(DEFAULT_MAZE)['walls']))")
    proc = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    where, n_walls = proc.stdout.split()
    assert Path(where).is_relative_to(site) and int(n_walls) > 0
    proc = subprocess.run([sys.executable, "-m", "hexlib", "reproduce", "--budget", "smoke"], capture_output=True,
                          text=True, env=env, cwd=tmp_path)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "clone of the hexlib repository" in proc.stderr
    assert not (site / "build").exists()


def test_pip_and_the_build_backend_are_pinned_and_hash_checked():
    lock = (ROOT / "bootstrap.lock").read_text()
    pins = dict(re.findall(r"^([a-z0-9-]+)==(\S+) \\$", lock, re.M))
    assert set(pins) == {"pip", "setuptools"}
    assert all(f"{name}=={version} \\\n    --hash=sha256:" in lock for name, version in pins.items())
    make = (ROOT / "Makefile").read_text()
    assert "--require-hashes --no-deps -r bootstrap.lock" in make and "--no-build-isolation -e ." in make
    assert "--upgrade pip" not in make


def test_the_citation_names_the_paper_and_the_software_and_the_changelog_the_version():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["type"] == "software" and cff["license"] == "MIT" and "version" not in cff  # the version lives in hexlib
    (paper,) = cff["references"]
    assert paper["title"] == PAPER and paper["year"] == 2017
    assert [a["family-names"] for a in paper["authors"]] == ["Yang", "Wang", "Calandra", "Contreras", "Levine", "Pister"]
    assert f"## [{hexlib.__version__}]" in (ROOT / "CHANGELOG.md").read_text()
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")


def _editable_checkout() -> Path | None:
    """The checkout this environment's hexlib is an editable install of (None: not an editable install)."""
    import importlib.metadata
    import json
    import sysconfig
    from urllib.parse import unquote, urlparse

    # Read from site-packages: the clone's own hexlib.egg-info (a build's leftover) has no direct_url.json.
    installed = importlib.metadata.distributions(name="hexlib", path=[sysconfig.get_paths()["purelib"]])
    text = next((d.read_text("direct_url.json") for d in installed), None)
    info = json.loads(text) if text else {}
    if not info.get("dir_info", {}).get("editable"):
        return None
    return Path(unquote(urlparse(info["url"]).path)).resolve()


@pytest.mark.skipif(_editable_checkout() != ROOT, reason="needs an editable install of this checkout (make .venv/.installed)")
def test_python_m_hexlib_works_from_the_folder_above_a_clone(tmp_path):
    # git clone names the clone hexlib; from its parent the clone itself looks like a namespace package hexlib.
    (tmp_path / "hexlib").symlink_to(ROOT, target_is_directory=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    proc = subprocess.run([sys.executable, "-m", "hexlib", "--version"], capture_output=True, text=True, cwd=tmp_path,
                          env=env)
    assert proc.returncode == 0 and proc.stdout.strip() == f"hexlib {hexlib.__version__}", proc.stderr[-2000:]


def test_make_lab_starts_even_as_root_and_its_kernels_give_no_transport_warning():
    import json
    import threading
    import urllib.request

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    token = "hexlib-test"
    # -o: never rebuild .venv from inside the tests.
    proc = subprocess.Popen(["make", "-s", "-o", ".venv/.installed", "lab",
                             f"LAB_ARGS=--no-browser --port={port} --ServerApp.token={token}"],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    lines = []
    reader = threading.Thread(target=lambda: lines.extend(proc.stdout), daemon=True)
    reader.start()

    def said(text: str, seconds: float) -> bool:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline and proc.poll() is None:
            if text in "".join(lines):
                return True
            time.sleep(0.2)
        return text in "".join(lines)

    try:
        assert said(f":{port}/lab", 120), "".join(lines)
        request = urllib.request.Request(f"http://127.0.0.1:{port}/api/kernels", data=b"{}", method="POST",
                                         headers={"Authorization": f"token {token}"})
        with urllib.request.urlopen(request, timeout=60) as answer:
            kernel = json.load(answer)["id"]
        assert said(f"Kernel started: {kernel}", 60), "".join(lines)
        time.sleep(5)  # the kernel logs its transport as its sockets open
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=30)
    output = "".join(lines)
    assert "without encryption" not in output, output  # IPC, as hexlib reproduce runs its kernels
    if hasattr(os, "geteuid") and os.geteuid() == 0:  # Jupyter refuses root unless told
        assert "Running as root is not recommended" not in output, output
