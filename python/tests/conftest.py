"""Shared fixtures: the repository's paths and the CLI binary the module is compared with.

The CLI is the one `cargo build --release` (or `cargo test --release`, as `.ci/test` runs it
first) leaves in the workspace's target folder; `VORTEX_APF_CLI` names another. A missing
binary fails the tests that need it with how to build it, never skips them.
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
MAPS = REPO / "tests" / "data" / "maps"


def _cli_path() -> Path:
    named = os.environ.get("VORTEX_APF_CLI")
    if named:
        return Path(named)
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    for profile in ("release", "debug"):
        candidate = target / profile / "vortex-apf"
        if candidate.exists():
            return candidate
    return target / "release" / "vortex-apf"


class Cli:
    """Runs the `vortex-apf` binary and reads what it prints."""

    def __init__(self, path: Path):
        self.path = path

    def run(self, *args: str, check: bool = True) -> subprocess.CompletedProcess:
        if not self.path.exists():
            pytest.fail(
                f"the vortex-apf binary is not at {self.path}: build it with "
                "`cargo build --release` or name it in VORTEX_APF_CLI"
            )
        done = subprocess.run(
            [str(self.path), *args], capture_output=True, text=True, cwd=REPO
        )
        if check and done.returncode != 0:
            pytest.fail(f"vortex-apf {' '.join(args)} failed ({done.returncode}): {done.stderr}")
        return done

    def json(self, *args: str):
        return json.loads(self.run(*args).stdout)

    def error_line(self, *args: str) -> str:
        """The one `error: ...` line a refused command prints, without its prefix."""
        done = self.run(*args, check=False)
        assert done.returncode == 2, done.stderr
        lines = [l for l in done.stderr.splitlines() if l.startswith("error: ")]
        assert len(lines) == 1, done.stderr
        return lines[0][len("error: "):]


@pytest.fixture(scope="session")
def cli() -> Cli:
    return Cli(_cli_path())
