"""The repository stands on its own: no citation of material a user does not have.

Code and docs cite primary sources (author, year, title, venue; standard and
clause; repository and path) and the project's own ``docs/``.  They must not
cite the development reference notes ("the handbook", its files
``dynamics.md``, ``optimization.md``, ``three-piece-bogie.md`` and its
``geometry.md``, which is not the project's ``docs/geometry.md``) nor the
paper's file path: the paper is cited by its title.

Allowed, because they are mechanisms and not citations: the environment
variable ``TREADOPT_REFERENCE_DIR`` and its default folder ``../shared/reference``
(the reference *data* of the tests marked ``reference``).

``PENDING`` lists files that other work is editing at the time this test was
written; they are swept later.  The set may only shrink: a listed file without
hits fails the test, so that the entry is removed as soon as the file is clean.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCANNED = ("src", "tests", "docs", "benchmarks", "examples", "README.md")
SUFFIXES = {".py", ".md", ".toml", ".txt", ".rst", ".cfg", ".ini", ".yaml", ".yml", ".json", ""}
THIS_FILE = Path(__file__).resolve()

#: Forbidden citation patterns (case-insensitive), with the reason shown on a hit.
PATTERNS = (
    # the published book "Handbook of Railway Vehicle Dynamics" (Iwnicki, ed.) is a
    # primary source; any other "handbook" is the reference notes
    (re.compile(r"handbook(?! of railway vehicle dynamics)", re.IGNORECASE), "the handbook"),
    (re.compile(r"\bdynamics\.md", re.IGNORECASE), "handbook file dynamics.md"),
    (re.compile(r"\boptimization\.md", re.IGNORECASE), "handbook file optimization.md"),
    (re.compile(r"three-piece-bogie\.md", re.IGNORECASE), "handbook file three-piece-bogie.md"),
    # any geometry.md that is not the project's own docs/geometry.md
    (re.compile(r"(?<!docs/)\bgeometry\.md", re.IGNORECASE), "handbook file geometry.md"),
    (re.compile(r"shared/paper", re.IGNORECASE), "path of the paper (cite its title)"),
    (re.compile(r"wheel-profile-optimization-mpga", re.IGNORECASE),
     "file name of the paper (cite its title)"),
    (re.compile(r"/work/shared", re.IGNORECASE), "absolute path of the reference notes"),
)

#: Files being edited elsewhere that still carry such citations; to be swept
#: (then removed from here).  Paths relative to the repository root.
PENDING: frozenset[str] = frozenset()


def citation_hits(text: str) -> list[tuple[int, str]]:
    """(line number, reason) of every forbidden citation in ``text``."""
    hits = []
    for number, line in enumerate(text.splitlines(), start=1):
        for pattern, reason in PATTERNS:
            if pattern.search(line):
                hits.append((number, reason))
    return hits


def _files(root: Path):
    for name in SCANNED:
        path = root / name
        if path.is_file():
            yield path
            continue
        if not path.is_dir():
            continue
        for p in sorted(path.rglob("*")):
            # build artefacts of an editable install (src/treadopt.egg-info) are
            # not the repository's text
            if (p.is_file() and p.suffix in SUFFIXES and p.resolve() != THIS_FILE
                    and "__pycache__" not in p.parts and not p.name.startswith(".")
                    and not any(part.endswith(".egg-info") for part in p.parts)):
                yield p


def _scan(root: Path = ROOT) -> dict[str, list[tuple[int, str]]]:
    """Hits per file (path relative to ``root``) in the scanned folders."""
    found = {}
    for path in _files(root):
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        hits = citation_hits(text)
        if hits:
            found[path.relative_to(root).as_posix()] = hits
    return found


@pytest.mark.parametrize(
    "line",
    [
        "see the handbook, section 3",
        "Handbook dynamics.md §3.2",
        "(dynamics.md §1.1)",
        "optimization.md §4.4 success rate",
        "three-piece-bogie.md §2.7",
        "HANDBOOK §2 (any case)",
        "EN 15302 closed form (geometry.md 6.3)",
        "geometry.md §2: S1002 flange",
        "the paper (shared/paper), Table 2",
        "The paper (wheel-profile-optimization-mpga.md), §4",
        "Data: /work/shared/reference/en15302",
    ],
)
def test_pattern_flags_a_citation(line):
    assert citation_hits(line), line


@pytest.mark.parametrize(
    "line",
    [
        "sources in docs/geometry.md, section 9",
        "(docs/geometry.md; minutes)",
        "TREADOPT_REFERENCE_DIR (default ../shared/reference)",
        '"Wheel Profile Optimization of Speed-up Freight Train Based on '
        'Multi-population Genetic Algorithm", §5.4',
        "EN 15302:2008+A1:2010, Annex B; docs/conicity.md section 1",
        "Kalker (1967), Table 6; vehicle dynamics of the wagon",
        "treadopt.contact.geometry and docs/vehicle-model.md",
        "Iwnicki (ed.), Handbook of Railway Vehicle Dynamics, 2nd ed., CRC 2019",
    ],
)
def test_pattern_passes_primary_citations(line):
    assert citation_hits(line) == []


def test_scan_sees_a_new_hit(tmp_path):
    # a file with a handbook citation is reported with its line; clean files are not
    (tmp_path / "src").mkdir()
    (tmp_path / "docs").mkdir()
    (tmp_path / "src" / "new_module.py").write_text('"""Model.\n\nValues from dynamics.md §2."""\n')
    (tmp_path / "docs" / "clean.md").write_text("Derivation: see docs/geometry.md.\n")
    (tmp_path / "README.md").write_text("The handbook says so.\n")
    assert _scan(tmp_path) == {
        "src/new_module.py": [(3, "handbook file dynamics.md")],
        "README.md": [(1, "the handbook")],
    }


def test_no_citation_of_unavailable_material():
    found = _scan()
    new = {f: h for f, h in found.items() if f not in PENDING}
    lines = [f"{f}:{n}: {reason}" for f, hits in sorted(new.items()) for n, reason in hits]
    assert not lines, (
        "cite the primary source (docs/ holds the derivations), not:\n" + "\n".join(lines)
    )


def test_pending_only_shrinks():
    found = _scan()
    clean = sorted(f for f in PENDING if f not in found)
    assert not clean, f"no longer has hits, remove from PENDING: {clean}"
