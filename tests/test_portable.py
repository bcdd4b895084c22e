"""``make portable``: the environment it runs the tests in really reduces numpy's
SIMD dispatch (tools/portable.py), so the stage cannot pass by doing nothing."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tools import portable

ROOT = Path(__file__).resolve().parents[1]

NAMES = ("NPY_DISABLE_CPU_FEATURES", "GLIBC_TUNABLES")


def check(env: dict) -> subprocess.CompletedProcess:
    clean = {k: v for k, v in os.environ.items() if k not in NAMES}
    return subprocess.run(
        [sys.executable, "-m", "tools.portable", "--check"],
        cwd=ROOT,
        env={**clean, **env},
        capture_output=True,
        text=True,
        timeout=60,
    )


@pytest.mark.skipif(
    not portable.dispatched_targets() or any(n in os.environ for n in NAMES),
    reason="numpy dispatches to no SIMD target here, or the stage is running now",
)
def test_portable_environment_leaves_numpy_only_its_baseline_kernels():
    env = portable.environment()
    assert set(env["NPY_DISABLE_CPU_FEATURES"].split()) == set(
        portable.dispatched_targets()
    )
    reduced = check(env)
    assert reduced.returncode == 0, reduced.stdout
    assert "baseline kernels only" in reduced.stdout
    # without it, --check fails and names what numpy still uses
    full = check({})
    assert full.returncode == 1
    assert env["NPY_DISABLE_CPU_FEATURES"].split()[0] in full.stdout


def test_portable_env_prints_shell_exports(capsys):
    assert portable.main(["--env"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert all(line.startswith("export ") for line in lines)
    assert [line.split("=")[0][7:] for line in lines] == list(portable.environment())
