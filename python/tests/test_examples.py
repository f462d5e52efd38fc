"""The example scripts of examples/python run and write their images (small sizes)."""
import subprocess
import sys

import pytest

from conftest import ROOT

SCRIPTS = {"compose.py": ["--width", "64"], "sweep.py": ["--width", "32"], "field.py": ["--n", "40"]}


@pytest.mark.parametrize("script", sorted(SCRIPTS))
def test_example_script_writes_its_image(script, tmp_path):
    if script != "compose.py":
        pytest.importorskip("matplotlib")
    out = tmp_path / (script[:-3] + ".png")
    subprocess.run([sys.executable, str(ROOT / "examples" / "python" / script), *SCRIPTS[script],
                    "-o", str(out)], check=True, cwd=tmp_path)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
