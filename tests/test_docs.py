"""The commands in README.md and docs/*.md run as written.

Every command line of a code block, and every inline `python scripts/...`,
`python -m parsph ...`, `parsph ...`, `mpirun ...` and `pytest ...`, is read
and checked against the code, without running anything heavier than the
scripts' ``--help``:

- each ``scripts/X.py`` and ``cases/X.yaml`` named exists;
- each ``--set KEY=VALUE`` (in a command, or on its own) is a valid case key:
  the case the command runs (cases/dam_break.yaml when it names none) is
  loaded with the overrides by :func:`parsph.config.load_case`;
- each ``--flag`` of a ``python scripts/X.py`` command is in the script's
  ``--help`` (one subprocess per script), and each option of a ``parsph``
  command is in parsph's own;
- each ``make`` target is in the Makefile and each ``tests/...`` file named
  exists;
- each relative link points at a file that exists (and at a heading of it,
  for ``#anchor`` links into markdown).
"""

from __future__ import annotations

import functools
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from parsph.cli import parser as parsph_parser
from parsph.config import CaseError, load_case

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_CASE = "cases/dam_break.yaml"
#: the first word of a command line (after any VAR=value)
PROGRAMS = {"python", "parsph", "mpirun", "make", "pytest"}
ENV_ASSIGNMENT = re.compile(r"[A-Z_][A-Z0-9_]*=\S*")
#: a placeholder key, as in ``--set KEY=VALUE``
PLACEHOLDER = re.compile(r"[A-Z_]+")


def doc_files():
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


@dataclass
class Command:
    where: str                       # file:line
    text: str
    kind: str = ""                   # script, parsph, make, pytest, set
    script: str = ""                 # scripts/X.py
    args: list = field(default_factory=list)


# ------------------------------------------------------------------ reading markdown

def split_blocks(text):
    """(code blocks, prose) of a markdown text: code blocks as lists of
    (line number, line) with the common indentation kept, prose as a list of
    (line number, line) with the code lines left out."""
    blocks, prose, current = [], [], None
    fence = None
    prev_blank = True
    for number, line in enumerate(text.split("\n"), 1):
        if fence is not None:
            if line.strip().startswith(fence):
                fence = None
                blocks.append(current)
                current = None
            else:
                current.append((number, line))
            continue
        if line.strip().startswith(("```", "~~~")):
            fence = line.strip()[:3]
            current = []
            continue
        if not line.strip():
            prev_blank = True
            if current is None:
                prose.append((number, line))
            continue
        if (line.startswith("    ") or line.startswith("\t")) and (prev_blank or current is not None):
            if current is None:
                current = []
                blocks.append(current)
            current.append((number, line))
        else:
            current = None
            prose.append((number, line))
        prev_blank = False
    if fence is not None and current:
        blocks.append(current)
    return blocks, prose


def tokens_of(line):
    """Shell words of a line, its comment dropped and the brackets of optional
    parts (``[--color C]``) taken off; YAML values such as ``[3,0]`` are kept."""
    line = re.sub(r"(^|\s)#.*$", "", line)
    out = []
    for tok in line.split():
        tok = tok.lstrip("[")
        while tok.endswith("]") and tok.count("]") > tok.count("["):
            tok = tok[:-1]
        if tok:
            out.append(tok)
    return out


def is_command(words):
    words = [w for w in words]
    while words and ENV_ASSIGNMENT.fullmatch(words[0]):
        words = words[1:]
    return bool(words) and words[0] in PROGRAMS


def block_commands(block):
    """The logical command lines of a code block: backslash continuations
    joined, and lines indented further than a command line taken as its
    continuation."""
    indent = min(len(l) - len(l.lstrip()) for _, l in block if l.strip())
    commands = []
    joining = False
    for number, line in block:
        if not line.strip():
            joining = False
            continue
        body = line[indent:]
        continued = joining or (body[:1].isspace() and commands and commands[-1][2])
        text = body.strip()
        if continued and commands:
            n, prev, ok = commands[-1]
            commands[-1] = (n, prev.rstrip("\\ ") + " " + text, ok)
        else:
            commands.append((number, text, is_command(tokens_of(text))))
        joining = text.endswith("\\")
    return [(n, t) for n, t, ok in commands if ok]


def inline_spans(prose):
    """Inline code spans of the prose, with the line each starts on; a span may
    run over a line break, not over a blank line."""
    spans = []
    paragraph = []

    def flush():
        if not paragraph:
            return
        joined = "\n".join(l for _, l in paragraph)
        for m in re.finditer(r"`([^`]+)`", joined):
            line = paragraph[0][0] + joined[: m.start()].count("\n")
            spans.append((line, m.group(1).replace("\n", " ")))
        paragraph.clear()

    for number, line in prose:
        if line.strip():
            paragraph.append((number, line))
        else:
            flush()
    flush()
    return spans


def simple_commands(words):
    """A command line's simple commands (split at &&, ;, |)."""
    current = []
    for w in words:
        if w in ("&&", ";", "|", "||"):
            if current:
                yield current
            current = []
        else:
            current.append(w)
    if current:
        yield current


def analyse(where, text, words):
    """The checkable commands of one simple command."""
    while words and ENV_ASSIGNMENT.fullmatch(words[0]):
        words = words[1:]
    if not words:
        return []
    head = words[0]
    if head == "mpirun":
        for k, w in enumerate(words[1:], 1):
            if w in ("parsph", "python"):
                return analyse(where, text, words[k:])
        return []
    if head == "python":
        if len(words) >= 3 and words[1] == "-m" and words[2] in ("parsph", "parsph.launch"):
            rest = words[3:]
            if words[2] == "parsph.launch" and rest[:1] in (["-n"], ["--ranks"]):
                rest = rest[2:]
            return [Command(where, text, "parsph", args=rest)]
        if len(words) >= 2 and words[1].startswith("scripts/"):
            return [Command(where, text, "script", script=words[1], args=words[2:])]
        return []
    if head.startswith("scripts/") and head.endswith(".py"):
        return [Command(where, text, "script", script=head, args=words[1:])]
    if head == "parsph":
        return [Command(where, text, "parsph", args=words[1:])]
    if head == "make":
        return [Command(where, text, "make", args=words[1:])]
    if head == "pytest":
        return [Command(where, text, "pytest", args=words[1:])]
    if head == "--set":
        return [Command(where, text, "set", args=words)]
    return []


@functools.lru_cache(maxsize=None)
def documents():
    """{file name: (text, code blocks, prose)} of README.md and docs/*.md."""
    out = {}
    for path in doc_files():
        text = path.read_text(encoding="utf-8")
        blocks, prose = split_blocks(text)
        out[path.relative_to(ROOT).as_posix()] = (text, blocks, prose)
    return out


@functools.lru_cache(maxsize=None)
def commands():
    found = []
    for name, (_, blocks, prose) in documents().items():
        for block in blocks:
            for number, text in block_commands(block):
                for words in simple_commands(tokens_of(text)):
                    found += analyse(f"{name}:{number}", text, words)
        for number, span in inline_spans(prose):
            words = tokens_of(span)
            if len(words) >= 2 and (words[0] in PROGRAMS or ENV_ASSIGNMENT.fullmatch(words[0])
                                    or words[0] == "--set"
                                    or re.fullmatch(r"scripts/[\w-]+\.py", words[0])):
                for simple in simple_commands(words):
                    found += analyse(f"{name}:{number}", span, simple)
    return found


def prose_text(name):
    """A document's prose with the inline code spans kept, code blocks out."""
    _, _, prose = documents()[name]
    return "\n".join(l for _, l in prose)


# ------------------------------------------------------------------ what the code has

@functools.lru_cache(maxsize=None)
def script_help(script):
    proc = subprocess.run([sys.executable, script, "--help"], cwd=ROOT, capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, f"{script} --help failed:\n{proc.stderr[-2000:]}"
    return proc.stdout


@functools.lru_cache(maxsize=None)
def parsph_help():
    return parsph_parser().format_help()


def flags_of(args):
    return sorted({a.split("=", 1)[0] for a in args if re.fullmatch(r"--[A-Za-z][\w-]*(=.*)?", a)})


def has_flag(help_text, flag):
    return re.search(rf"(?<![\w-]){re.escape(flag)}(?![\w-])", help_text) is not None


def overrides_of(args):
    out = []
    for k, a in enumerate(args):
        if a == "--set" and k + 1 < len(args):
            value = args[k + 1]
        elif a.startswith("--set="):
            value = a[len("--set="):]
        else:
            continue
        if not PLACEHOLDER.fullmatch(value.split("=", 1)[0]):
            out.append(value)
    return out


def case_of(args):
    """The case a command runs: a cases/X.yaml it names, or a scene name
    (scripts/study.py SCENE), else the dam break."""
    for a in args:
        if a.endswith(".yaml") and (ROOT / a).is_file():
            return a
        if re.fullmatch(r"[a-z_]+", a) and (ROOT / "cases" / f"{a}.yaml").is_file():
            return f"cases/{a}.yaml"
    return DEFAULT_CASE


def heading_anchors(path):
    """GitHub's anchors of a markdown file's headings."""
    anchors = set()
    _, prose = split_blocks(path.read_text(encoding="utf-8"))
    for _, line in prose:
        m = re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m:
            slug = re.sub(r"[^\w\- ]", "", m.group(1).lower()).replace(" ", "-")
            anchors.add(slug)
    return anchors


# ------------------------------------------------------------------ tests

def test_the_commands_are_found():
    kinds = {c.kind for c in commands()}
    assert {"script", "parsph", "make", "set"} <= kinds
    assert len(commands()) > 50
    # .ci/run calls `make test`, and the README says so
    readme = [c for c in commands() if c.where.startswith("README.md:")]
    assert any(c.kind == "make" and c.args[:1] == ["test"] for c in readme)
    assert any(c.kind == "make" and c.args[:1] == ["run"] for c in readme)


def test_named_scripts_and_cases_exist():
    missing = []
    for name, (text, _, _) in documents().items():
        for m in re.finditer(r"(?<![\w/.-])(scripts/[\w-]+\.py)\b", text):
            if not (ROOT / m.group(1)).is_file():
                missing.append(f"{name}: {m.group(1)}")
        for m in re.finditer(r"(?<![\w/.-])(cases/[\w-]+\.yaml)\b", text):
            if not (ROOT / m.group(1)).is_file():
                missing.append(f"{name}: {m.group(1)}")
        # the case tables name the files without their folder
        for m in re.finditer(r"^\| `([a-z_]+\.yaml)` \|", text, re.M):
            if not (ROOT / "cases" / m.group(1)).is_file():
                missing.append(f"{name}: cases/{m.group(1)}")
        for m in re.finditer(r"(?<![\w/.-])(tests/[\w-]+\.py)\b", text):
            if not (ROOT / m.group(1)).is_file():
                missing.append(f"{name}: {m.group(1)}")
    for c in commands():
        if c.kind == "script" and not (ROOT / c.script).is_file():
            missing.append(f"{c.where}: {c.script}")
    assert not missing, "named but not there:\n" + "\n".join(sorted(set(missing)))


def test_set_keys_are_case_keys():
    groups = {}
    for c in commands():
        overrides = overrides_of(c.args)
        if overrides:
            groups.setdefault((case_of(c.args), tuple(overrides)), []).append(c.where)
    assert groups
    bad = []
    for (case, overrides), where in sorted(groups.items()):
        try:
            load_case(ROOT / case, list(overrides))
        except CaseError as err:
            bad.append(f"{', '.join(where)}: {case} --set {' --set '.join(overrides)}: {err}")
    assert not bad, "overrides refused:\n" + "\n".join(bad)


def test_script_flags_are_accepted():
    wanted = {}
    for c in commands():
        if c.kind == "script" and (ROOT / c.script).is_file():
            flags = flags_of(c.args)
            if flags:
                wanted.setdefault(c.script, []).append((c.where, flags))
    assert wanted
    bad = []
    for script, uses in sorted(wanted.items()):
        help_text = script_help(script)
        for where, flags in uses:
            bad += [f"{where}: {script} {flag}" for flag in flags if not has_flag(help_text, flag)]
    assert not bad, "options the scripts do not take:\n" + "\n".join(bad)


def test_parsph_options_are_accepted():
    bad = []
    for c in commands():
        if c.kind == "parsph":
            bad += [f"{c.where}: parsph {flag}" for flag in flags_of(c.args)
                    if not has_flag(parsph_help(), flag)]
    assert not bad, "options parsph does not take:\n" + "\n".join(bad)


def test_make_targets_and_test_files_exist():
    makefile = (ROOT / "Makefile").read_text()
    targets = set(re.findall(r"^([\w.-]+)\s*:", makefile, re.M))
    bad = []
    for c in commands():
        if c.kind == "make":
            bad += [f"{c.where}: make {t}" for t in c.args if not t.startswith("-")
                    and "=" not in t and t not in targets]
        if c.kind == "pytest":
            bad += [f"{c.where}: {a}" for a in c.args if a.startswith("tests/")
                    and not (ROOT / a.split("::")[0]).exists()]
    assert not bad, "not there:\n" + "\n".join(bad)


def test_relative_links_point_at_files():
    bad = []
    for name in documents():
        here = (ROOT / name).parent
        text = re.sub(r"`[^`]*`", "", prose_text(name))
        for m in re.finditer(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)", text):
            target = m.group(1)
            if re.match(r"[a-z][a-z0-9+.-]*:", target):
                continue                         # http:, https:, mailto:
            path, _, anchor = target.partition("#")
            file = (here / path).resolve() if path else ROOT / name
            if not file.exists():
                bad.append(f"{name}: {target}")
            elif anchor and file.suffix == ".md" and anchor not in heading_anchors(file):
                bad.append(f"{name}: {target} (no such heading)")
    assert not bad, "broken links:\n" + "\n".join(bad)


@pytest.mark.parametrize("line, words", [
    ("python scripts/plot_particles.py RUN.h5 [--color pressure|speed] [--vmin V --vmax V]",
     ["python", "scripts/plot_particles.py", "RUN.h5", "--color", "pressure|speed",
      "--vmin", "V", "--vmax", "V"]),
    ("parsph cases/dam_break.yaml --set walls.0.end=[3,0]   # a comment",
     ["parsph", "cases/dam_break.yaml", "--set", "walls.0.end=[3,0]"]),
])
def test_the_reader_takes_commands_apart(line, words):
    assert tokens_of(line) == words
