# SPDX-License-Identifier: Apache-2.0
"""The plotting example runs as a user runs it and writes its picture."""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def test_the_plot_script_draws_a_run(tmp_path):
    out = tmp_path / "errors.png"
    done = subprocess.run([sys.executable, os.path.join(HERE, "plot_errors.py"), "quickstart", str(out)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "4 estimators over 140 s of quickstart" in done.stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20000
