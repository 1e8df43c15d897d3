"""Open the built book (book/_build/html) in headless Chromium and check what a reader sees:
every page loads, the mathematics is typeset by the book's own MathJax, the figures are
there, and nothing is fetched from the network. Saves screenshots in book/_build/screenshots.

Skips, saying why, when the book is not built (`make book` builds it and then runs this
test) or when no Chromium is installed (Debian: `apt-get install chromium`).
"""

import base64
import re
import shutil
import subprocess
import tempfile
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "book" / "_build" / "html"
SHOTS = ROOT / "book" / "_build" / "screenshots"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]

pytestmark = [
    pytest.mark.skipif(not (HTML / "index.html").is_file(),
                       reason=f"the book is not built ({HTML}/index.html missing): run make book"),
    pytest.mark.skipif(CHROMIUM is None, reason="no chromium on PATH (apt-get install chromium)"),
]

SKIP_PAGES = {"genindex.html", "search.html", "py-modindex.html"}
PAGES = sorted(str(p.relative_to(HTML)) for p in HTML.rglob("*.html")
               if p.name not in SKIP_PAGES and "_static" not in p.parts
               and "_sources" not in p.parts) if HTML.is_dir() else []
MATH_PAGES = ["intro.html", "notebooks/ch4_fdes.html", "errata.html"]
FIGURE_PAGES = ["intro.html", "taxonomy.html", "notebooks/ch4_fdes.html",
                "notebooks/ch5_navigation.html"]


def chromium(*args, timeout=180):
    with tempfile.TemporaryDirectory() as profile:
        r = subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={profile}", *args],
                           capture_output=True, text=True, timeout=timeout)
    return r


CONSOLE = {}   # page -> the messages its scripts wrote to the console


def dom(page: str) -> str:
    r = chromium("--virtual-time-budget=15000", "--enable-logging=stderr", "--v=0",
                 "--dump-dom", (HTML / page).as_uri())
    assert r.returncode == 0, r.stderr[-2000:]
    CONSOLE[page] = re.findall(r":CONSOLE[^\]]*\] (.*)", r.stderr)
    return r.stdout


@pytest.fixture(scope="module")
def doms():
    cache = {}

    def get(page):
        if page not in cache:
            cache[page] = dom(page)
        return cache[page]
    return get


def test_every_page_loads(doms):
    assert "index.html" in PAGES and "api.html" in PAGES
    for page in PAGES:
        d = doms(page)
        assert "<article" in d and "</html>" in d, page
        assert "output traceback" not in d, f"{page}: a cell failed"   # myst-nb error output
        # nothing from the network: scripts, styles and images are all local
        for url in re.findall(r'(?:src|href)="(https?://[^"]+)"', d):
            assert not re.search(r"\.(js|css|woff2?|png|svg)(\?|$)", url), (page, url)


@pytest.mark.parametrize("page", MATH_PAGES)
def test_mathematics_is_typeset_offline(doms, page):
    d = doms(page)
    assert "_static/mathjax/tex-mml-chtml.js" in d, "MathJax must come from the book itself"
    assert "<mjx-container" in d, f"{page}: MathJax did not typeset"
    assert "MathJax_Main" in d or "mjx-c" in d
    assert "<mjx-merror" not in d, f"{page}: MathJax could not typeset some formula"
    # an extension MathJax loads on demand (\boldsymbol, \require, ...) missing from the book's
    # copy (book/_static/mathjax) shows only here: "Can't load ..." on the console
    failed = [m for m in CONSOLE[page] if "Can't load" in m or "Uncaught" in m]
    assert not failed, failed


@pytest.mark.parametrize("page", FIGURE_PAGES)
def test_figures_appear(doms, page):
    d = doms(page)
    srcs = re.findall(r'<img[^>]*\bsrc="([^"]+)"', d)
    assert srcs, f"{page}: no figure"
    for src in srcs:
        if src.startswith("data:"):
            assert len(base64.b64decode(src.split(",", 1)[1] + "==")) > 100, src[:60]
        else:
            path = Path(unquote(urlparse(src).path))
            if not path.is_absolute():
                path = (HTML / page).parent / path
            assert path.is_file() and path.stat().st_size > 100, (page, src)


def test_screenshot():
    SHOTS.mkdir(parents=True, exist_ok=True)
    for page in ("intro.html", "taxonomy.html"):
        out = SHOTS / page.replace(".html", ".png")
        out.unlink(missing_ok=True)
        r = chromium("--virtual-time-budget=15000", "--window-size=1280,1800",
                     f"--screenshot={out}", (HTML / page).as_uri())
        assert r.returncode == 0, r.stderr[-2000:]
        assert out.is_file() and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert out.stat().st_size > 20_000, f"{out} looks blank"
