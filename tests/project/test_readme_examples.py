"""Every python example of the README runs, in order, as a reader would paste them."""

import os
import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def test_readme_python_examples_run(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), re.S)
    assert len(blocks) >= 4
    monkeypatch.chdir(tmp_path)  # the examples write files (gains.csv)
    ns: dict = {}
    for i, block in enumerate(blocks):
        exec(compile(block, f"README.md python block {i}", "exec"), ns)  # noqa: S102
    # what the examples claim: named linear models over 150 slices, a schedule read back
    assert ns["sys"].ninputs == 2 and "beta_cmd" in ns["sys"].input_labels
    assert ns["lm"] is not None
    # the schedule written and read back is the schedule designed (CSV round trip)
    back = ns["GainSchedule"].from_csv("gains.csv").at(75.0)
    want = ns["s"].at(75.0)
    assert os.path.exists("gains.csv")
    np.testing.assert_allclose(back.a0, want.a0, rtol=1e-9)
    np.testing.assert_allclose(back.a1_s, want.a1_s, rtol=1e-9)
