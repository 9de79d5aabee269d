"""Every relative link of README.md and docs/**/*.md leads somewhere: the file exists, and a
``#anchor`` names a heading of the page it points to (GitHub's anchor rule: lower case, spaces
to hyphens, punctuation dropped, repeats numbered)."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
MARKDOWN_LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
FENCED_BLOCK = re.compile(r"^```.*?^```", flags=re.S | re.M)
HEADING = re.compile(r"^#{1,6} (.*)$", flags=re.M)


def _pages():
    return [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


def _prose(path: Path) -> str:
    """The page without its code blocks (a link inside code is an example, not a link)."""
    return FENCED_BLOCK.sub("", path.read_text(encoding="utf-8"))


def _anchors(path: Path) -> set:
    seen: dict = {}
    anchors = set()
    for heading in HEADING.findall(_prose(path)):
        slug = re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")
        count = seen.get(slug, 0)
        seen[slug] = count + 1
        anchors.add(slug if count == 0 else f"{slug}-{count}")
    return anchors


def _relative_links(path: Path):
    for target in MARKDOWN_LINK.findall(_prose(path)):
        if re.match(r"[a-zA-Z][a-zA-Z0-9+.-]*:", target):  # http:, mailto: ...: not ours to check
            continue
        yield target


def test_the_docs_are_found():
    assert (ROOT / "README.md").is_file()
    assert len(_pages()) > 5


@pytest.mark.parametrize("page", _pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_of_a_page_resolves(page):
    broken = []
    for target in _relative_links(page):
        file_part, _, anchor = target.partition("#")
        destination = (page.parent / file_part).resolve() if file_part else page
        if not destination.exists():
            broken.append(f"{target}: no such file")
        elif anchor and destination.suffix == ".md" and anchor not in _anchors(destination):
            broken.append(f"{target}: no heading with that anchor")
    assert not broken, f"{page.relative_to(ROOT)}: " + "; ".join(broken)


def test_a_broken_link_is_caught(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("# Title\n\n[here](missing.md) and [there](#title) and [gone](#nowhere)\n")
    targets = list(_relative_links(page))
    assert targets == ["missing.md", "#title", "#nowhere"]
    assert "title" in _anchors(page) and "nowhere" not in _anchors(page)
