"""Every relative link of the README and docs/ leads somewhere: the file exists, and an #anchor names a heading
of that page (GitHub's slugs). Pages move (the lab notebook went to docs/notebook/); a test keeps the links
that users follow from rotting silently."""
import re

import pytest

from analysis.io.files import ROOT  # noqa: E402
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^(```|~~~)")


def _prose(text):
    """The page without its fenced code blocks (a deck's `[...]` is not a link)."""
    out, fenced = [], False
    for line in text.splitlines():
        if FENCE.match(line.strip()):
            fenced = not fenced
            continue
        if not fenced:
            out.append(re.sub(r"`[^`]*`", "", line))
    return out


def slugs(page):
    """The anchors GitHub gives the headings of a page: lower case, punctuation dropped, spaces to hyphens, a
    repeated slug numbered -1, -2, ..."""
    seen, out = {}, set()
    for line in _headings(page):
        slug = re.sub(r"[^\w\- ]", "", line.strip().lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        out.add(slug if n == 0 else f"{slug}-{n}")
    return out


def _headings(page):
    fenced = False
    for line in page.read_text(encoding="utf-8").splitlines():
        if FENCE.match(line.strip()):
            fenced = not fenced
        elif not fenced and re.match(r"#{1,6} ", line):
            yield re.sub(r"^#+ ", "", line).replace("`", "").replace("\\", "")


def links(page):
    for m in LINK.finditer("\n".join(_prose(page.read_text(encoding="utf-8")))):   # a link's text may wrap
        target = m.group(1) or m.group(2)
        if not re.match(r"[a-z]+:", target):
            yield target


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve(page):
    broken = []
    for target in links(page):
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            broken.append(f"{target}: no such file")
        elif anchor and dest.suffix == ".md" and anchor not in slugs(dest):
            broken.append(f"{target}: no heading #{anchor} in {dest.relative_to(ROOT)}")
    assert not broken, f"{page.relative_to(ROOT)}: " + "; ".join(broken)


def test_the_slugs_follow_github():
    page = ROOT / "docs" / "reproduction.md"
    assert "the-protocol---preset-paper-and-why" in slugs(page)


def test_a_broken_link_is_found(tmp_path):
    (tmp_path / "a.md").write_text("# Top\n\nsee [b](b.md) and [here](#top) and [gone](#nowhere)\n")
    found = list(links(tmp_path / "a.md"))
    assert found == ["b.md", "#top", "#nowhere"]
    assert "top" in slugs(tmp_path / "a.md") and "nowhere" not in slugs(tmp_path / "a.md")
