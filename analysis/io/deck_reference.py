"""The decks' variables as the decks declare them: each `variable NAME index DEFAULT  # comment` line (with the
comment's indented continuation lines) and what the deck's checks require of each (their messages).
analysis.cli.reference_pages writes docs/deck-variables.md from them.
"""
import re
from pathlib import Path

from .files import ROOT

DECK = ROOT / "inputs" / "in.dislocation.lmp"
FAST = ROOT / "inputs" / "in.fast.lmp"
CHECKS = (ROOT / "inputs" / "include" / "check_params.lmp", ROOT / "inputs" / "include" / "check_relations.lmp")

VARIABLE_RE = re.compile(r"^variable\s+(\w+)\s+index\s+(\S+)\s*(?:#\s?(.*))?$")
CONTINUATION_RE = re.compile(r"^\s+#\s?(.*)$")
CHECK_RE = re.compile(r"check_msg string '(\w+) = \$\{\w+\} ([^']*)'")
UNIT_RE = re.compile(r"\[([^\]]+)\]")


def deck_variables(path):
    """{name: (default, comment)} of a deck's index variables, in the deck's order."""
    out, last = {}, None
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        m = VARIABLE_RE.match(line)
        if m:
            last = m[1]
            out[last] = (m[2], (m[3] or "").strip())
            continue
        c = CONTINUATION_RE.match(line)
        if c and last is not None:
            default, comment = out[last]
            out[last] = (default, f"{comment} {c[1].strip()}".strip())
        else:
            last = None
    return out


def deck_checks(paths=CHECKS):
    """{name: [what the check requires, ...]} from the messages of the deck's checks (check_params.lmp, generated
    from inputs/parameters.txt, then check_relations.lmp), in order, without repeats; the
    finiteness check, which every number has, is left out ('${other}' references read as the other's name)."""
    out = {}
    text = "".join(Path(p).read_text(encoding="utf-8") for p in paths)
    for name, rule in CHECK_RE.findall(text):
        rule = re.sub(r"\$\{(\w+)\}", r"\1", re.sub(r" = \$\{\w+\}", "", rule))
        if rule == "is not a finite number":
            continue
        rules = out.setdefault(name, [])
        if rule not in rules:
            rules.append(rule)
    return out
