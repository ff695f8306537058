"""The release files agree on one version: VERSION holds it (one MAJOR.MINOR.PATCH line), and CMakeLists.txt's
project(), analysis.__version__, CITATION.cff and CHANGELOG.md take it from there or state the same string;
CITATION.cff and LICENSE name the same license (GPL-2.0-or-later, the GPL version 2 text)."""
import re

from analysis.io.files import ROOT  # noqa: E402

import analysis  # noqa: E402

SEMVER = re.compile(r"^(0|[1-9]\d*)\.(0|[1-9]\d*)\.(0|[1-9]\d*)$")   # numeric only: CMake's project() takes no more


def version():
    lines = (ROOT / "VERSION").read_text().splitlines()
    assert len(lines) == 1, f"VERSION must hold one line, not {lines!r}"
    assert SEMVER.match(lines[0]), f"VERSION holds {lines[0]!r}, not MAJOR.MINOR.PATCH"
    return lines[0]


def cff_value(key, text):
    """A top-level scalar of CITATION.cff (quoted or not)."""
    m = re.search(rf"^{re.escape(key)}:[ \t]*(\"[^\"\n]*\"|'[^'\n]*'|[^\n#]*?)[ \t]*(?:#.*)?$", text, re.M)
    assert m, f"CITATION.cff has no top-level {key}:"
    return m[1].strip("\"'")


def test_version_file_holds_one_semantic_version():
    version()


def test_analysis_version_is_the_file():
    assert analysis.__version__ == version()


def test_cmake_project_takes_the_version_from_the_file():
    text = (ROOT / "CMakeLists.txt").read_text()
    code = "\n".join(line.split("#", 1)[0] for line in text.splitlines())
    project = re.search(r"^\s*project\s*\(([^)]*)\)", code, re.M)
    assert project, "no project() in CMakeLists.txt"
    args = project[1].split()
    assert "VERSION" in args, "project() has no VERSION"
    arg = args[args.index("VERSION") + 1]
    assert not re.search(r"\bVERSION\s+\d", project[1]), f"a literal version in project({project[1].strip()})"
    var = re.fullmatch(r"\$\{(\w+)\}", arg)
    assert var, f"project(VERSION {arg}) is not a variable read from VERSION"
    before = code[:project.start()]
    assert re.search(r"file\s*\(\s*STRINGS\s+\"?\$\{CMAKE_CURRENT_SOURCE_DIR\}/VERSION\"?", before), \
        "CMakeLists.txt does not read VERSION before project()"
    assert re.search(rf"(string\s*\(\s*STRIP\s+\S+|file\s*\(\s*STRINGS\s+\S+|set\s*\()\s*{var[1]}\b", before), \
        f"{var[1]} is not set before project()"


def test_citation_states_the_version_and_the_license():
    text = (ROOT / "CITATION.cff").read_text()
    assert cff_value("cff-version", text) == "1.2.0"
    assert cff_value("version", text) == version()
    assert cff_value("license", text) == "GPL-2.0-or-later"
    assert re.search(r"^\s+- type: article$", text, re.M), "CITATION.cff does not reference the paper"
    assert "Dislocation Glides in Monolayered Granular Media: Effect of Lattice Constant" in text


def test_changelog_has_the_version_newest_first_on_the_release_date():
    text = (ROOT / "CHANGELOG.md").read_text()
    sections = re.findall(r"^## \[([^\]]+)\] - (\d{4}-\d\d-\d\d)\s*$", text, re.M)
    assert sections, "CHANGELOG.md has no '## [X.Y.Z] - YYYY-MM-DD' section"
    assert sections[0][0] == version(), f"the newest CHANGELOG.md section is {sections[0][0]}, not {version()}"
    assert sections[0][1] == cff_value("date-released", (ROOT / "CITATION.cff").read_text())
    assert [s[1] for s in sections] == sorted((s[1] for s in sections), reverse=True)


def test_license_is_the_gpl_version_2():
    text = (ROOT / "LICENSE").read_text()
    assert "GNU GENERAL PUBLIC LICENSE" in text
    assert "Version 2" in text
    assert "GPL-2.0-or-later" in text
