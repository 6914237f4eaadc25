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


def _toml_blocks(path):
    import re
    return re.findall(r"```toml\n(.*?)```", path.read_text(), re.S)


def test_the_guide_scene_and_effect_blocks_are_valid_scenes():
    """Every TOML block of the guide is a scene the toolkit accepts (an effect block
    alone is put under a plain scene), so a renamed key or effect parameter shows here;
    and every example or page the guide links to exists."""
    import re
    import tomllib

    from sim.scene import Scene

    guide = ROOT / "docs" / "guide"
    blocks = [b for page in sorted(guide.glob("*.md")) for b in _toml_blocks(page)]
    assert len(blocks) >= 7
    for block in blocks:
        data = tomllib.loads(block)
        scene = Scene.from_dict({"name": "guide", **data})
        for name in data.get("effects", {}):
            assert name in scene.effects
    for page in guide.glob("*.md"):
        for link in re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", page.read_text()):
            if "://" not in link:
                assert (page.parent / link).exists(), f"{page.name} links to missing {link}"
