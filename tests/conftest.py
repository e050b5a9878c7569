import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

REAL_MESHES = ROOT / "meshes" / "real"

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def renderer():
    from render_helpers import make_renderer

    return make_renderer()
