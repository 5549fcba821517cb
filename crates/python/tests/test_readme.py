"""The README's notebook example ("From Python") runs as written, and says
what it returns."""

from __future__ import annotations

import os
import re
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT


def readme_example() -> str:
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## From Python") :]
    section = section[: section.index("\n## ", 1)]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 1, "one notebook example in the README's From Python section"
    return blocks[0]


class _Plot(types.ModuleType):
    """matplotlib.pyplot where matplotlib is not installed: records the calls."""

    def __init__(self) -> None:
        super().__init__("matplotlib.pyplot")
        self.calls: list = []

    def plot(self, *args, **kwargs):  # type: ignore[no-untyped-def]
        self.calls.append(args)
        return []


def test_the_readme_example_runs_and_its_comments_hold(monkeypatch: pytest.MonkeyPatch) -> None:
    plt = _Plot()
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        package = types.ModuleType("matplotlib")
        package.pyplot = plt  # type: ignore[attr-defined]
        monkeypatch.setitem(sys.modules, "matplotlib", package)
        monkeypatch.setitem(sys.modules, "matplotlib.pyplot", plt)
    monkeypatch.chdir(ROOT)
    scope: dict = {}
    exec(compile(readme_example(), "README.md", "exec"), scope)
    s, a, c, t = scope["s"], scope["a"], scope["c"], scope["t"]
    # "# 0.88, 50.0"
    assert s.crew.rowers[0].rigging.inboard_m == 0.88 and s.sample_rate_hz == 50.0
    # "the twin's 0.99/0.947 and −43.5/−52.1 N back"
    assert np.allclose(c.gains, [0.99, 0.947], atol=0.01), c.gains
    assert np.allclose(c.offsets_n, [-43.5, -52.1], atol=2.0), c.offsets_n
    # "≈ 0 once calibrated"
    calibrated = s.analyze(correction=c).rower_motion.forces.return_error_m
    assert max(abs(x) for x in calibrated) < 0.1 * max(abs(x) for x in a.rower_motion.forces.return_error_m)
    assert len(t) == 41 * 41 and t.best is not None
    assert scope["df"].shape[0] == len(t)
    e = scope["ea"]
    assert e.sources["piece"] == 2 and len(e.export.pieces) == 2
    if plt.calls:
        assert len(plt.calls[0][0]) == a.strokes.samples
    assert len(scope["st"].table["stroke"]) == len(scope["st"].rows)
    # "the outing's three paces, one row each"
    assert len(scope["seg"].table["rate_spm"]) == 3
    assert scope["tr"].assumed and scope["tr"].assumed[0]["field"]
    assert os.getcwd() == str(ROOT)


def test_the_readme_example_passes_mypy_strict(tmp_path: Path) -> None:
    api = pytest.importorskip("mypy.api")
    example = tmp_path / "readme_example.py"
    example.write_text(readme_example())
    config = tmp_path / "mypy.ini"
    # matplotlib is the user's, not the package's: its types may be missing.
    config.write_text("[mypy]\nstrict = True\n[mypy-matplotlib.*]\nignore_missing_imports = True\n")
    out, err, status = api.run(["--config-file", str(config), "--no-incremental", str(example)])
    assert status == 0, out + err


def test_the_docstrings_examples_run_as_doctests(monkeypatch: pytest.MonkeyPatch) -> None:
    import doctest
    import warnings

    import rowdyn

    monkeypatch.chdir(ROOT)
    finder = doctest.DocTestFinder()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rowdyn.RowdynWarning)
        for name in rowdyn.__all__:
            # module=False: the API is defined in private modules and documented as rowdyn.X.
            for test in finder.find(getattr(rowdyn, name), f"rowdyn.{name}", module=False, globs={"rowdyn": rowdyn, "np": np}):
                runner.run(test)
    assert runner.tries > 0 and runner.failures == 0, (runner.tries, runner.failures)
