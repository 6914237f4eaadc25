"""Doc pages whose examples run: the README's Python block and docs/sim.md."""
import doctest
from pathlib import Path

ROOT = Path(__file__).parents[1]


def _run(path, min_examples):
    res = doctest.testfile(str(path), module_relative=False,
                           optionflags=doctest.NORMALIZE_WHITESPACE)
    assert res.attempted >= min_examples
    assert res.failed == 0


def test_readme_python_block():
    _run(ROOT / "README.md", 10)


def test_sim_doc_examples():
    _run(ROOT / "docs" / "sim.md", 8)


def test_the_reference_page_is_generated_from_the_code():
    """docs/reference.md is what `python -m sim.reference` prints (scene keys from the
    Scene dataclass and its docstring, effects from the registry, observables), and every
    Scene field and every registered effect parameter is on it with a description."""
    import dataclasses
    from pathlib import Path

    from sim.core.registry import EFFECTS
    from sim.reference import reference, scene_fields
    from sim.scene import Scene

    page = Path(__file__).parents[1].joinpath("docs", "reference.md").read_text()
    assert page == reference(), "run `python -m sim.reference > docs/reference.md`"
    described = scene_fields()
    for f in dataclasses.fields(Scene):
        assert described.get(f.name), f"Scene.{f.name} has no line in the Scene docstring"
    for eff in EFFECTS.values():
        assert f"### `{eff.name}`" in page
        for p in eff.params:
            assert f"| `{p.name}` |" in page and p.doc
