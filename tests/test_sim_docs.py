"""docs/sim.md examples run as doctests."""
import doctest
from pathlib import Path


def test_sim_doc_examples():
    doc = Path(__file__).parents[1] / "docs" / "sim.md"
    res = doctest.testfile(str(doc), module_relative=False,
                           optionflags=doctest.NORMALIZE_WHITESPACE)
    assert res.attempted >= 8
    assert res.failed == 0
