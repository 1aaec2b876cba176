"""The Python examples of README.md and the book in docs/ run, so they cannot rot.

Each page that shows a ```python block is replayed top to bottom in a scratch folder of its own,
as a reader would follow it: its ```console commands run first where they stand (their output is
checked by the Rust suite, `tests/docs.rs`; here only that they succeed, or fail with the `? N`
status the page shows), and its ```python blocks run in one namespace, in order. The folder holds
links to the repository's tests/, assets/, docs/ and python/ and to the files beside the page,
as the Rust suite's does. Figures use matplotlib's Agg backend.
"""

import os
import re
import shlex
import subprocess
from pathlib import Path

import pytest

from conftest import REPO, _cli_path

# A fence line as CommonMark has it: up to three spaces, three backticks or more, and no
# backtick after them (a line that starts with an inline code span is prose).
FENCE = re.compile(r"^( {0,3})(`{3,})([^`]*)$")


def _pages():
    pages = [REPO / "README.md", *sorted((REPO / "docs").rglob("*.md"))]
    return [
        p
        for p in pages
        if any(lang == "python" for lang, _ in _blocks(p.read_text(encoding="utf-8")))
    ]


def _blocks(text):
    """(language, body) of each fenced block, in order."""
    blocks, lang, body, fence = [], None, [], None
    for line in text.splitlines():
        m = FENCE.match(line)
        if fence is None:
            if m:
                fence, lang, body = m.group(2), m.group(3).strip().split(",")[0], []
        elif m and m.group(2).startswith(fence) and not m.group(3).strip():
            blocks.append((lang, "\n".join(body) + "\n"))
            fence = None
        else:
            body.append(line)
    return blocks


def _commands(console):
    """(argv, expected status) of each `$ ` line of a console block."""
    found, lines = [], console.splitlines()
    for i, line in enumerate(lines):
        if not line.startswith("$ "):
            continue
        words = shlex.split(line[2:])
        status = 0
        if i + 1 < len(lines) and lines[i + 1].startswith("? "):
            status = int(lines[i + 1][2:])
        found.append((words, status))
    return found


def _scratch(page, tmp_path):
    work = tmp_path / "work"
    work.mkdir()
    for top in ("tests", "assets", "docs", "python"):
        (work / top).symlink_to(REPO / top)
    for beside in page.parent.iterdir():
        if beside.is_file() and beside.suffix != ".md" and not (work / beside.name).exists():
            (work / beside.name).symlink_to(beside)
    return work


@pytest.mark.parametrize("page", _pages(), ids=lambda p: str(p.relative_to(REPO)))
def test_page_examples_run(page, tmp_path, monkeypatch):
    work = _scratch(page, tmp_path)
    monkeypatch.chdir(work)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    cli = _cli_path()
    namespace = {"__name__": "__docs__"}
    ran = 0
    for lang, body in _blocks(page.read_text(encoding="utf-8")):
        if lang == "console":
            for words, status in _commands(body):
                env = dict(os.environ)
                while words and "=" in words[0] and not words[0].startswith("-"):
                    key, value = words.pop(0).split("=", 1)
                    env[key] = value
                assert words[0] == "vortex-apf", f"{page}: a console example runs {words[0]}"
                if not cli.exists():
                    pytest.fail(f"the vortex-apf binary is not at {cli}: build it first")
                done = subprocess.run([str(cli), *words[1:]], cwd=work, env=env,
                                      capture_output=True, text=True)
                assert done.returncode == status, (
                    f"{page}: `{' '.join(words)}` exited {done.returncode}: {done.stderr}"
                )
        elif lang == "python":
            code = compile(body, f"{page.relative_to(REPO)} (python block {ran + 1})", "exec")
            exec(code, namespace)  # noqa: S102 - the page's own example
            ran += 1
    assert ran > 0
