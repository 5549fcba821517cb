"""The package as a user meets it: a clean namespace, documented classes,
sessions that pickle (multiprocessing, joblib), results for notebooks."""

from __future__ import annotations

import pickle
import pydoc
from pathlib import Path

import numpy as np

import rowdyn


def test_the_namespace_is_the_api() -> None:
    public = [n for n in dir(rowdyn) if not n.startswith("_")]
    assert sorted(public) == sorted(n for n in rowdyn.__all__ if not n.startswith("_"))
    for name in ("Any", "Dict", "np", "os", "tempfile", "Union", "Optional"):
        assert name not in dir(rowdyn), name
    for name in rowdyn.__all__:
        assert getattr(rowdyn, name) is not None


def test_help_of_session_says_how_to_open_one() -> None:
    text = pydoc.render_doc(rowdyn.Session, renderer=pydoc.plaintext)
    assert "Session.load" in text and "Session(native)" not in text
    for method in ("analyze", "strokes", "segments", "fit_params", "assumed"):
        assert method in text, method
    assert "Parameters" in (rowdyn.Session.load.__doc__ or "")


def test_the_sweep_docstring_gives_catch_shift_in_ms() -> None:
    doc = rowdyn.sweep.__doc__ or ""
    assert "catch_shift" in doc and "ms" in doc[doc.index("catch_shift") : doc.index("catch_shift") + 80]


def test_a_session_pickles_as_its_path_and_opens_again(double: Path) -> None:
    s = rowdyn.Session.load(double, drop_bad_strokes=True)
    back = pickle.loads(pickle.dumps(s))
    assert isinstance(back, rowdyn.Session)
    assert back.path == s.path and back.rows == s.rows
    assert np.array_equal(back.time_s, s.time_s)
    assert back.analyze().to_dict() == s.analyze().to_dict()


def test_an_export_piece_pickles_with_its_piece() -> None:
    from conftest import FIXTURES

    e = rowdyn.Session.load(FIXTURES / "sessions/m2-_pieces/m2__pieces_export.csv", piece=2)
    back = pickle.loads(pickle.dumps(e))
    assert back.rows == e.rows and back.is_export


def test_results_pickle_and_render_in_a_notebook(double: Path) -> None:
    s = rowdyn.Session.load(double)
    c = rowdyn.calibrate(s, bootstrap=0)
    assert pickle.loads(pickle.dumps(c.to_dict())) == c.to_dict()
    assert "<table>" in c._repr_html_()
    t = rowdyn.sweep(s, grid={"r1_inboard": [0.0, 0.02]}, mode="ForceConstrained", threads=1)
    assert "<table>" in t._repr_html_() and "configurations" in t._repr_html_()
