import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def robosoccer_cli() -> str:
    """The robosoccer binary: $ROBOSOCCER_BIN, else target/release/robosoccer, built if need be."""
    named = os.environ.get("ROBOSOCCER_BIN")
    if named:
        return named
    binary = ROOT / "target" / "release" / "robosoccer"
    if not binary.exists():
        cargo = shutil.which("cargo")
        if cargo is None:
            pytest.skip("no robosoccer binary and no cargo to build it")
        subprocess.run([cargo, "build", "--release", "-p", "robosoccer"], cwd=ROOT, check=True)
    return str(binary)
