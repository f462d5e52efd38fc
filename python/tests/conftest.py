import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.yaml"))


def cli_path():
    """The command-line program to compare with: $RAYMARCH_CLI, else build/raymarch."""
    p = os.environ.get("RAYMARCH_CLI") or str(ROOT / "build" / "raymarch")
    return p if os.path.isfile(p) and os.access(p, os.X_OK) else shutil.which("raymarch")


@pytest.fixture
def cli():
    p = cli_path()
    if not p:
        pytest.skip("no raymarch command to compare with (set RAYMARCH_CLI)")
    return p
