"""The documentation site: built as ``make docs`` builds it, with every warning an error, its
gallery run, then read as a browser would: every link and resource inside the site resolves,
nothing is fetched from outside it, and in headless Chromium the start page and a gallery page
load every figure (and the model page typesets every formula).

It runs last in a session (tests/conftest.py), after the tests that compile the models'
kernels into numba's cache, which the gallery's examples then reuse.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = [pytest.mark.slow, pytest.mark.site]


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids: set[str] = set()
        self.links: list[tuple[str, str]] = []  # (tag.attribute, url)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "a" and a.get("name"):
            self.ids.add(a["name"])
        for key in ("href", "src"):
            if a.get(key) is not None:
                self.links.append((f"{tag}.{key}", a[key]))


def _parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site") / "html"
    build = subprocess.run([sys.executable, "-m", "sphinx", "-b", "html", "-W", "--keep-going", "-q",
                            str(ROOT / "docs"), str(out)], capture_output=True, text=True,
                           cwd=ROOT, timeout=900)
    assert build.returncode == 0, (build.stdout + build.stderr)[-4000:]
    return out


def test_pages_and_generated_references(site):
    for page in ("index", "getting-started", "model", "validation", "architecture", "case-files",
                 "survival", "estimate", "api", "changelog", "cli/index", "gallery/index"):
        assert (site / f"{page}.html").is_file(), page
    # One page per command, from the command line itself.
    import typer

    from rotordrop.cli import app

    root = typer.main.get_command(app)
    ctx = root.context_class(root, info_name="rotordrop")
    for name in root.list_commands(ctx):
        text = (site / "cli" / f"{name}.html").read_text()
        cmd = root.get_command(ctx, name)
        for p in cmd.params:
            for opt in p.opts:
                if opt.startswith("--"):
                    assert opt in text, (name, opt)
    api = (site / "api.html").read_text()
    for name in ("rotordrop.simulate", "rotordrop.load_config", "rotordrop.sweep.sweep",
                 "rotordrop.estimate.estimate", "rotordrop.fe.craig_bampton"):
        assert f'id="{name}"' in api, name
    # Seven worked examples, each with its figures.
    examples = sorted((site / "gallery").glob("plot_*.html"))
    assert len(examples) == 7, examples
    for ex in examples:
        imgs = [u for t, u in _parse(ex).links if t == "img.src" and "sphx_glr_plot_" in u]
        assert imgs, ex.name


def test_links_inside_the_site_resolve_and_nothing_comes_from_outside(site):
    pages = {p: _parse(p) for p in site.rglob("*.html")}
    assert len(pages) > 20
    broken, external = [], []
    for path, page in pages.items():
        for what, url in page.links:
            parts = urlsplit(url)
            if parts.scheme in ("http", "https") or url.startswith("//"):
                if what in ("script.src", "link.href", "img.src"):
                    external.append((path.name, url))  # a resource the page would fetch
                continue
            if parts.scheme in ("mailto", "data", "javascript"):
                continue
            target = path if not parts.path else (path.parent / unquote(parts.path)).resolve()
            if target.is_dir():
                target = target / "index.html"
            if not target.exists():
                broken.append((str(path.relative_to(site)), url))
                continue
            frag = unquote(parts.fragment)
            if frag and target.suffix == ".html" and frag not in pages.get(target, _Page()).ids:
                broken.append((str(path.relative_to(site)), url))
    assert not broken, broken[:20]
    assert not external, external[:20]


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    return None


def _rendered(page: Path, profile: Path) -> dict[str, str]:
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--no-first-run", "--allow-file-access-from-files", f"--user-data-dir={profile}",
             "--virtual-time-budget=20000"]
    dom = subprocess.run([_chromium(), *flags, "--dump-dom", page.as_uri()], capture_output=True,
                         text=True, timeout=180).stdout
    body = re.search(r"<body[^>]*>", dom)
    assert body, dom[:500]
    return dict(re.findall(r'(data-[a-z]+)="([^"]*)"', body.group(0)))


@pytest.mark.skipif(_chromium() is None, reason="no Chromium installed (CI installs Debian's "
                    "chromium; locally: apt-get install chromium)")
def test_pages_render_in_headless_chromium(site, tmp_path):
    start = _rendered(site / "index.html", tmp_path / "p1")
    loaded, total = map(int, start["data-figures"].split("/"))
    assert loaded == total
    example = _rendered(site / "gallery" / "plot_01_paper_case.html", tmp_path / "p2")
    loaded, total = map(int, example["data-figures"].split("/"))
    assert total >= 2 and loaded == total, example
    model = _rendered(site / "model.html", tmp_path / "p3")
    m = re.fullmatch(r"(\d+) rendered, (\d+) errors", model["data-maths"])
    assert m and int(m.group(1)) >= 50 and m.group(2) == "0", model
