"""``docs/api.md`` is generated from the code (``docs/make_api.py``) and up to date."""

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_api_page_is_generated_and_current():
    spec = importlib.util.spec_from_file_location("make_api", ROOT / "docs" / "make_api.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    want = mod.page()
    assert (ROOT / "docs" / "api.md").read_text() == want, \
        "docs/api.md is stale: run .venv/bin/python docs/make_api.py"
    assert "## `lvctl.signoff`" in want and "vehicle_signoff" in want
