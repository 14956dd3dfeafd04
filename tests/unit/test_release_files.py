"""One version, one licence, one citation: the files of a release agree with the package."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

from rotordrop import __version__

ROOT = Path(__file__).resolve().parents[2]


def test_version_has_one_source():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert "version" in project["dynamic"] and "version" not in project
    assert re.fullmatch(r"\d+\.\d+\.\d+(\.dev\d+|rc\d+)?", __version__)
    cff = (ROOT / "CITATION.cff").read_text()
    assert re.search(rf"^version: {re.escape(__version__)}$", cff, re.M)
    changelog = (ROOT / "CHANGELOG.md").read_text()
    first = re.search(r"^## (\S+)", changelog, re.M)
    assert first and first.group(1) == __version__  # the newest entry is this version


def test_licence_and_citation():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "BSD-3-Clause"
    assert project["license-files"] == ["LICENSE"]
    assert (ROOT / "LICENSE").read_text().startswith("BSD 3-Clause License")
    cff = (ROOT / "CITATION.cff").read_text()
    assert re.search(r"^cff-version: 1\.2\.0$", cff, re.M)
    assert re.search(r"^license: BSD-3-Clause$", cff, re.M)
    assert re.search(r"^type: software$", cff, re.M)
    # The paper the model implements is among the references.
    refs = cff[cff.index("references:"):]
    for name in ("Sun", "Yang", "Zhao", "Yan", "Shi"):
        assert f"family-names: {name}" in refs
    assert "year: 2021" in refs


def test_cli_prints_the_version():
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "rotordrop", "--version"], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 0
    assert out.stdout.strip() == f"rotordrop {__version__}"
