"""Import a study script from ``studies/`` by name (shared by the study tests)."""

import importlib.util
import sys
from pathlib import Path

STUDIES = Path(__file__).resolve().parents[2] / "studies"


def load_study(name: str):
    """Import ``studies/<name>.py`` as module ``name`` and return it."""
    if str(STUDIES) not in sys.path:
        sys.path.insert(0, str(STUDIES))  # studies import their small helpers by name
    spec = importlib.util.spec_from_file_location(name, STUDIES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod  # dataclasses resolve their module through sys.modules
    spec.loader.exec_module(mod)
    return mod
