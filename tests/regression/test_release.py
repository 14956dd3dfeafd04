"""The release a user installs: the wheel and sdist that ``python -m build`` makes, installed into
a fresh virtual environment and run from outside the checkout.

The fresh environment gets the wheel alone (``--no-deps``, offline); its dependencies are those
of the development environment, seen through a ``.pth`` line (resolving numba, scipy and the
rest anew from the registry would take minutes). ``pip check`` then holds the wheel's declared
requirements against them. The checkout's editable hook is not among them (a ``.pth`` file in
a folder named by another ``.pth`` line is not run), and the test asserts that the package
imported is the wheel's.
"""

from __future__ import annotations

import email
import os
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import warnings
import zipfile
from pathlib import Path

import pytest

from rotordrop import __version__

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def dist(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("dist")
    subprocess.run([sys.executable, "-m", "build", "--no-isolation", "--outdir", str(out), str(ROOT)],
                   check=True, capture_output=True, text=True, timeout=300)
    return out


def _wheel(dist: Path) -> Path:
    (whl,) = dist.glob("rotordrop-*.whl")
    return whl


def test_wheel_metadata_and_contents(dist):
    whl = _wheel(dist)
    assert whl.name == f"rotordrop-{__version__}-py3-none-any.whl"
    with zipfile.ZipFile(whl) as z:
        names = z.namelist()
        meta = email.message_from_bytes(z.read(f"rotordrop-{__version__}.dist-info/METADATA"))
        licence = z.read(f"rotordrop-{__version__}.dist-info/licenses/LICENSE").decode()
    assert meta["Version"] == __version__
    assert meta["License-Expression"] == "BSD-3-Clause"
    assert meta["License-File"] == "LICENSE"
    assert "BSD 3-Clause License" in licence
    assert any(r.startswith("numba") for r in meta.get_all("Requires-Dist"))
    # Package data: the presets' data files and the type marker travel with the code.
    assert "rotordrop/presets/sun2021_flexible.npz" in names
    assert "rotordrop/py.typed" in names
    # Numba's cache and bytecode are this machine's, never the package's.
    assert not [n for n in names if n.endswith((".nbi", ".nbc", ".pyc")) or "__pycache__" in n]
    # Every module of the checkout's package is in the wheel.
    src = {p.relative_to(ROOT / "src").as_posix() for p in (ROOT / "src" / "rotordrop").rglob("*.py")}
    assert src <= set(names), sorted(src - set(names))[:5]


def test_sdist_contents(dist):
    (sdist,) = dist.glob("rotordrop-*.tar.gz")
    assert sdist.name == f"rotordrop-{__version__}.tar.gz"
    with tarfile.open(sdist) as t:
        names = {n.split("/", 1)[1] for n in t.getnames() if "/" in n}
    for need in ("LICENSE", "CHANGELOG.md", "CITATION.cff", "README.md", "pyproject.toml",
                 "src/rotordrop/presets/sun2021_flexible.npz", "docs/conf.py"):
        assert need in names, need
    assert not [n for n in names if n.endswith((".nbi", ".nbc")) or n.startswith(("out/", ".venv/"))]


def _fresh_venv(tmp_path: Path, wheel: Path) -> Path:
    venv = tmp_path / "venv"
    base = getattr(sys, "_base_executable", sys.executable)
    subprocess.run([base, "-m", "venv", str(venv)], check=True, timeout=120)
    py = venv / "bin" / "python"
    subprocess.run([py, "-m", "pip", "install", "--quiet", "--no-deps", "--no-index", str(wheel)],
                   check=True, timeout=300)
    site = Path(subprocess.run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               check=True, capture_output=True, text=True).stdout.strip())
    (site / "dev_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return venv


def _read_only(pkg: Path) -> list[str] | None:
    """A command prefix under which the installed package's folder cannot be written, as in a
    system-wide install: for a user, its write bits taken away; for root (CI), who writes
    anywhere, a read-only bind mount in a private mount namespace. None where neither works."""
    if os.geteuid() != 0:
        for path in [pkg, *pkg.rglob("*")]:
            if path.is_dir():
                path.chmod(0o555)
        return []
    if shutil.which("unshare") is None:
        return None
    mount = (f"mount --bind '{pkg}' '{pkg}' && mount -o remount,bind,ro '{pkg}' && "
             f"! touch '{pkg}/probe' 2>/dev/null")
    probe = subprocess.run(["unshare", "-m", "sh", "-c", mount], capture_output=True)
    if probe.returncode != 0:
        return None
    return ["unshare", "-m", "sh", "-c", mount + ' && exec "$@"', "sh"]


def test_installed_wheel_runs_outside_the_checkout(dist, tmp_path):
    venv = _fresh_venv(tmp_path, _wheel(dist))
    py = venv / "bin" / "python"
    work = tmp_path / "elsewhere"
    home = tmp_path / "home"
    work.mkdir()
    home.mkdir()
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "PYTHON", "VIRTUAL_ENV"))}
    env.update(HOME=str(home), PATH=f"{venv / 'bin'}:{env.get('PATH', '')}")
    env.pop("XDG_CACHE_HOME", None)
    check = subprocess.run([py, "-m", "pip", "check"], capture_output=True, text=True, cwd=work, env=env)
    assert check.returncode == 0, check.stdout + check.stderr
    where = subprocess.run([py, "-c", "import rotordrop; print(rotordrop.__file__, rotordrop.__version__)"],
                           check=True, capture_output=True, text=True, cwd=work, env=env).stdout.split()
    assert Path(where[0]).is_relative_to(venv), where
    assert where[1] == __version__
    pkg = Path(where[0]).parent
    # The package's data file is read from the installed package: the flexible preset's
    # finite-element matrices.
    data = subprocess.run([py, "-c", "import rotordrop.presets.sun2021_flexible as m; "
                           "print(m.__file__, m.finite_elements().nodes_m.size)"],
                          capture_output=True, text=True, cwd=work, env=env)
    assert data.returncode == 0, data.stderr[-2000:]
    module, n_nodes = data.stdout.split()
    assert Path(module).is_relative_to(venv) and int(n_nodes) > 2

    cmd = [str(venv / "bin" / "rotordrop"), "simulate", "--t-end", "0.05", "--quiet",
           "-o", str(work / "run.nc"), "--summary-json", str(work / "summary.json")]
    prefix = _read_only(pkg)
    if prefix is None:
        warnings.warn("could not make the installed package read-only here (root without unshare -m): "
                      "the cache's fallback to the user's folder is not checked", stacklevel=1)
    checkout_caches = _caches(ROOT / "src")
    run = subprocess.run([*(prefix or []), *cmd], capture_output=True, text=True, cwd=work, env=env,
                         timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    assert (work / "run.nc").stat().st_size > 0
    import json

    summary = json.loads((work / "summary.json").read_text())
    assert summary["valid_result"] is True
    assert summary["t_end_s"] == pytest.approx(0.05)

    # The compiled kernels went to numba's cache where this user may write: beside the
    # installed package when that is writable, else the user's cache folder. Never into the
    # checkout.
    in_pkg = list(pkg.rglob("*.nbi"))
    in_home = list((home / ".cache" / "numba").rglob("*.nbi")) if (home / ".cache").exists() else []
    if prefix is not None:  # the package's folder was read-only: the user's cache folder
        assert not in_pkg and in_home, (in_pkg[:3], in_home[:3])
    else:  # a user's own venv: beside the package
        assert in_pkg and not in_home, (in_pkg[:3], in_home[:3])
    assert _caches(ROOT / "src") == checkout_caches  # nothing compiled into the checkout


def _caches(folder: Path) -> dict[str, float]:
    return {str(p): p.stat().st_mtime for p in folder.rglob("*.nbi")}
