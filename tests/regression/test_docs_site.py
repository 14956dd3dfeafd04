"""The documentation site: built as ``make docs`` builds it, with every warning an error and
no network (where a network namespace can be made), its gallery run, then read as a browser
would: every link and resource inside the site resolves,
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
import warnings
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
        for candidate in (a.get("srcset") or "").split(","):
            if candidate.strip():
                self.links.append((f"{tag}.src", candidate.split()[0]))


def _parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


def _offline() -> list[str]:
    """A prefix that runs a command with no network at all (a private network namespace, which
    root may make), so that the build shows it needs none. Where that is not possible the build
    runs with the network reachable, and a warning in the test summary says so."""
    probe = ["unshare", "-n", "true"]
    if shutil.which("unshare") and subprocess.run(probe, capture_output=True).returncode == 0:
        return ["unshare", "-n"]
    warnings.warn("no network namespace could be made here: the site is built with the network "
                  "reachable (its pages are still checked to fetch nothing from outside)", stacklevel=2)
    return []


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site") / "html"
    build = subprocess.run([*_offline(), sys.executable, "-m", "sphinx", "-b", "html", "-W", "--keep-going",
                            "-q", str(ROOT / "docs"), str(out)], capture_output=True, text=True,
                           cwd=ROOT, timeout=900)
    assert build.returncode == 0, (build.stdout + build.stderr)[-4000:]
    return out


def test_pages_and_generated_references(site):
    for page in ("index", "getting-started", "model", "validation", "architecture", "case-files",
                 "survival", "estimate", "api", "changelog", "cli/index", "gallery/index"):
        assert (site / f"{page}.html").is_file(), page
    # One page per command and subcommand, from the command line itself, with every option.
    sys.path.insert(0, str(ROOT / "docs" / "_ext"))
    import cli_pages
    import typer

    from rotordrop.cli import app

    root = typer.main.get_command(app)
    commands = list(cli_pages._commands(root, root.context_class(root, info_name="rotordrop")))
    assert {"simulate", "sweep", "params-show", "params-validate"} <= {"-".join(p) for p, _, _ in commands}
    for path, cmd, _ in commands:
        text = (site / "cli" / f"{'-'.join(path)}.html").read_text()
        for p in cmd.params:
            for opt in (*p.opts, *getattr(p, "secondary_opts", ())):
                if opt.startswith("--"):
                    assert (opt in text) != bool(getattr(p, "hidden", False)), (path, opt)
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


def site_problems(site: Path) -> tuple[list, list]:
    """(broken, external): every link or resource of a page that does not resolve inside the
    site (a missing file, a missing anchor, a path that leaves the site), and every resource a
    page would fetch from outside it (a script, a stylesheet, an image)."""
    site = site.resolve()
    pages = {p.resolve(): _parse(p) for p in site.rglob("*.html")}
    broken, external = [], []
    for path, page in pages.items():
        where = str(path.relative_to(site))
        for what, url in page.links:
            parts = urlsplit(url)
            if parts.scheme in ("http", "https") or url.startswith("//"):
                if what.split(".")[0] in ("script", "link", "img", "iframe", "source", "video", "audio",
                                          "embed"):
                    external.append((where, url))
                continue
            if parts.scheme in ("mailto", "data", "javascript"):
                continue
            target = path if not parts.path else (path.parent / unquote(parts.path)).resolve()
            if target.is_dir():
                target = target / "index.html"
            if not target.is_relative_to(site) or not target.exists():
                broken.append((where, url))
                continue
            frag = unquote(parts.fragment)
            if frag and target.suffix == ".html" and frag not in pages.get(target, _Page()).ids:
                broken.append((where, url))
    return broken, external


def test_the_link_check_finds_each_kind_of_fault(tmp_path):
    site = tmp_path / "site"
    (site / "sub").mkdir(parents=True)
    (site / "b.html").write_text('<h1 id="there">B</h1><img src="sub/fig.png">')
    (site / "sub" / "fig.png").write_bytes(b"png")
    (site / "a.html").write_text(
        '<a href="b.html#there">fine</a> <a href="#top" id="top">fine</a> <a href="https://x.org">fine</a>'
        '<a href="missing.html">1</a> <a href="b.html#nowhere">2</a> <a href="../outside.html">3</a>'
        '<img srcset="sub/fig.png 1x, sub/gone.png 2x"> <script src="https://cdn.example/x.js"></script>')
    (tmp_path / "outside.html").write_text("<p>not the site's</p>")
    broken, external = site_problems(site)
    assert sorted(u for _, u in broken) == ["../outside.html", "b.html#nowhere", "missing.html",
                                            "sub/gone.png"]
    assert external == [("a.html", "https://cdn.example/x.js")]


def test_links_inside_the_site_resolve_and_nothing_comes_from_outside(site):
    assert len(list(site.rglob("*.html"))) > 20
    broken, external = site_problems(site)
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


needs_chromium = pytest.mark.skipif(_chromium() is None, reason="no Chromium installed (CI installs "
                                    "Debian's chromium; locally: apt-get install chromium)")


def _figures(attrs: dict[str, str]) -> tuple[int, int]:
    loaded, total = map(int, attrs["data-figures"].split("/"))
    return loaded, total


def _maths(attrs: dict[str, str]) -> tuple[int, int, int]:
    m = re.fullmatch(r"(\d+) of (\d+) rendered, (\d+) errors", attrs["data-maths"])
    assert m, attrs
    return int(m.group(1)), int(m.group(2)), int(m.group(3))


@needs_chromium
def test_the_browser_check_sees_a_missing_figure_and_a_tex_mistake(tmp_path):
    """The page script's counts on a page with one figure missing, an undefined macro and an
    unbalanced brace (the site's own MathJax and script)."""
    import importlib.util

    mathjax = Path(importlib.util.find_spec("sphinx-mathjax-offline").origin).parent / "static" / "mathjax"
    page = tmp_path / "page.html"
    shutil.copytree(mathjax, tmp_path / "mathjax")
    shutil.copy(ROOT / "docs" / "_static" / "figures-loaded.js", tmp_path)
    shutil.copy(ROOT / "docs" / "figures" / "fig3_whirl_vs_ctf.png", tmp_path / "fig.png")
    page.write_text(
        '<html><head><script defer src="mathjax/tex-chtml.js"></script>'
        '<script src="figures-loaded.js"></script></head><body>'
        '<img src="fig.png"><img src="gone.png">'
        '<div class="math">\\[x = \\undefinedmacro y\\]</div><div class="math">\\[x = {y\\]</div>'
        '<div class="math">\\[x = y\\]</div></body></html>')
    attrs = _rendered(page, tmp_path / "profile")
    assert _figures(attrs) == (1, 2)
    rendered, total, errors = _maths(attrs)
    assert total == 3 and rendered < total and errors >= 1


@needs_chromium
def test_pages_render_in_headless_chromium(site, tmp_path):
    for page, at_least in (("index.html", 1), ("validation.html", 4),
                           ("gallery/plot_01_paper_case.html", 4)):
        attrs = _rendered(site / page, tmp_path / page.replace("/", "_"))
        loaded, total = _figures(attrs)
        assert total >= at_least and loaded == total, (page, attrs)
    rendered, total, errors = _maths(_rendered(site / "model.html", tmp_path / "model"))
    assert total >= 50 and rendered == total and errors == 0, (rendered, total, errors)
