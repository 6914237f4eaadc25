"""Issue 30: inputs no list names, generated (hypothesis). For every generated scene
dictionary, TOML text, curve file (bytes and texts), command line and array handed to
the public API the property is one of two outcomes: a valid result with finite
numbers, or one ShockError (``InputError`` and its kin) - exit status 2 with one line
for the command - within a time and memory bound; never a traceback, a hang, a numba
typing error, or an existing file changed.

Each property runs twice: with a small fixed budget in the default suite (the
examples are derandomized, tests/conftest.py) and with twenty times as many under
``-m fuzz``. Every failure they found stays as an explicit ``@example``."""
import inspect
import io
import math
import os
import sys
import resource
import tomllib
from contextlib import redirect_stderr, redirect_stdout
from datetime import timedelta
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import fitting
import shock_cli
import sim
import sim.initial
import sim.sweep
import theory
from shockbase.curves import load_curves
from shockbase.errors import ShockError
from sim.core.registry import EFFECTS

MORE = 20           # the budget under -m fuzz, relative to the default suite's
MEMORY_BOUND = 1.5e9  # bytes the peak resident memory may grow during one property


def fuzz(n, *, examples=(), deadline=20, **given_kw):
    """The property `body` as two tests: `n` examples in the default suite (the test
    returned), MORE * n under ``-m fuzz`` (added to the module as <name>_more);
    `examples` (dicts of keyword arguments) always run first."""
    def deco(body):
        def make(budget, mark):
            def test(*a, **kw):
                peak0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
                body(*a, **kw)
                peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
                assert peak - peak0 < MEMORY_BOUND, f"peak memory grew by {peak - peak0:.3g} B"
            test.__name__ = test.__qualname__ = body.__name__ + ("_more" if mark else "")
            test.__signature__ = inspect.signature(body)
            test.__doc__ = body.__doc__
            t = given(**given_kw)(test)
            for e in examples:
                t = example(**e)(t)
            t = settings(max_examples=budget, deadline=timedelta(seconds=deadline),
                         suppress_health_check=[HealthCheck.too_slow,
                                                HealthCheck.function_scoped_fixture,
                                                HealthCheck.data_too_large])(t)
            return pytest.mark.fuzz(t) if mark else t
        more = make(MORE * n, True)
        vars(sys.modules[body.__module__])[more.__name__] = more
        return make(n, False)
    return deco


def one_error(call):
    """call()'s result, or None when it raised one ShockError whose message is one line;
    any other exception fails the property."""
    try:
        return call()
    except ShockError as exc:
        text = str(exc)
        assert text and "\n" not in text.strip() and "Traceback" not in text, text
        return None


# ---- values of every kind -----------------------------------------------------------
scalars = st.one_of(st.none(), st.booleans(), st.integers(-10 ** 15, 10 ** 15),
                    st.floats(), st.text(max_size=6),
                    st.sampled_from([0, 1, 2, 3, -1, 0.5, 1e-300, 1e300, 2 ** 63, "1e3"]))
values = st.one_of(scalars, st.lists(scalars, max_size=4),
                   st.dictionaries(st.text(max_size=6), scalars, max_size=3))
SCENE_KEYS = [f for f in sim.Scene.__dataclass_fields__] + ["impulse_points", "bogus"]
effect_tables = st.dictionaries(
    st.sampled_from(sorted(EFFECTS) + ["nope"]),
    st.one_of(values, st.dictionaries(
        st.sampled_from(sorted({p.name for e in EFFECTS.values() for p in e.params}) +
                        ["nope"]), values, max_size=3)), max_size=2)
scene_dicts = st.dictionaries(st.sampled_from(SCENE_KEYS), values, max_size=8).flatmap(
    lambda d: st.just(d) | effect_tables.map(lambda e: {**d, "effects": e}))


def _check_scene(s):
    """A scene that was accepted: its sizes are checked (a number or one line), and it
    survives its own TOML unchanged."""
    if s is None:
        return
    one_error(lambda: sim.initial.check_feasible(s))
    again = sim.Scene.from_dict(tomllib.loads(s.to_toml()))
    assert again == s and again.hash() == s.hash()


@fuzz(60, d=scene_dicts, examples=[
    {"d": {"n_samples": 10 ** 9}},                     # issue 30: 24 GB before dying
    {"d": {"effects": {"hopping": []}}},
    {"d": {"seeds": [2 ** 63]}},
    {"d": {"box": 1e300, "cell_size": 1e300}},
    {"d": {"snapshot_times": [float("nan")]}},
    {"d": {"effects": True, "impulse_points": True}},      # found: TypeError
])
def test_scene_dicts(d):
    _check_scene(one_error(lambda: sim.Scene.from_dict(d)))


toml_values = st.one_of(
    st.integers(-10 ** 20, 10 ** 20).map(str), st.floats().map(
        lambda x: "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")
        if math.isinf(x) else repr(x)),
    st.text(max_size=6).map(lambda s: '"' + s.replace("\\", "").replace('"', "") + '"'),
    st.sampled_from(["true", "[]", "[1, 2]", "{}", '"quick"', "1979-05-27", "[[1]]",
                     "0x10", "1_000"]))
toml_lines = st.one_of(
    st.tuples(st.sampled_from(SCENE_KEYS), toml_values).map(lambda kv: f"{kv[0]} = {kv[1]}"),
    st.sampled_from(["[effects.hopping]", "[effects.ambient]", "[effects]", "[sweep]",
                     "[effects.viscoelastic]", "# comment", "", "=", "[[x]]"]),
    st.text(max_size=12))


@fuzz(40, lines=st.lists(toml_lines, max_size=10), bom=st.booleans(),
      examples=[{"lines": ["n_samples = 1000000000"], "bom": False},
                {"lines": ['name = "x"'], "bom": True}])
def test_toml_texts(tmp_path_factory, lines, bom):
    p = tmp_path_factory.mktemp("toml") / "s.toml"
    p.write_bytes((b"\xef\xbb\xbf" if bom else b"") + "\n".join(lines).encode("utf-8",
                                                                             "surrogatepass"))
    _check_scene(one_error(lambda: sim.Scene.load(p)))
    one_error(lambda: sim.sweep.load_sweep(p))


@fuzz(40, data=st.binary(max_size=400), examples=[
    {"data": b"\xef\xbb\xbft,R\n1,2\n"},                 # issue 30: a BOM was refused
    {"data": b"\xff\xfe"}, {"data": b",\n,\n"}, {"data": b"t,R\n"},
    {"data": b"PK\x03\x04garbage"}])
def test_curve_bytes(tmp_path_factory, data):
    p = tmp_path_factory.mktemp("curve") / "c.csv"
    p.write_bytes(data)
    curves = one_error(lambda: load_curves(p))
    for c in curves or []:
        assert len(c.t) == len(c.R) > 0 and c.t.dtype == c.R.dtype == float


numbers = st.floats(-1e6, 1e6, allow_nan=False).filter(lambda x: abs(x) > 1e-6 or x == 0)


@fuzz(40, rows=st.lists(st.tuples(numbers, numbers), min_size=1, max_size=12,
                        unique_by=lambda r: r[0]),
      delim=st.sampled_from([",", ";", "\t", "  "]), comma=st.booleans(),
      header=st.sampled_from([None, "t,R", "time,radius", "t [t_c],R (diameters)"]),
      bom=st.booleans(), crlf=st.booleans(), comment=st.booleans(), examples=[
          {"rows": [(0.0, 0.0)], "delim": "  ", "comma": False, "header":   # found: R nan
           "t [t_c],R (diameters)", "bom": False, "crlf": False, "comment": False}])
def test_curve_texts_read_back_their_numbers(tmp_path_factory, rows, delim, comma, header,
                                             bom, crlf, comment):
    """A table written in any of the dialects reads back as the numbers written."""
    comma = comma and delim != ","          # decimal commas need another separator
    cell = (lambda x: repr(x).replace(".", ",")) if comma else repr
    lines = ["# made by a test"] if comment else []
    if header:
        lines.append(header.replace(",", delim))
    lines += [delim.join((cell(a), cell(b))) for a, b in rows]
    text = ("\r\n" if crlf else "\n").join(lines) + "\n"
    p = tmp_path_factory.mktemp("curve") / "c.csv"
    p.write_bytes((b"\xef\xbb\xbf" if bom else b"") + text.encode())
    (c,) = load_curves(p, sort=True)
    want = sorted(rows)
    assert np.array_equal(c.t, [a for a, _ in want]) and np.array_equal(c.R, [b for _, b in want])


# ---- the command line ---------------------------------------------------------------
TINY = ('name = "tiny"\nbox = 30.0\nt_end = 10.0\nn_samples = 3\nseeds = [1]\n'
        'observables = ["radius", "moving"]\n')


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A folder of inputs the command lines name: a scene, a finished run, a curve."""
    d = tmp_path_factory.mktemp("cli")
    (d / "tiny.toml").write_text(TINY)
    assert shock_cli.main(["simulate", str(d / "tiny.toml"), "-o", str(d / "run"),
                           "-q"]) == 0
    (d / "curve.csv").write_text("t,R\n" + "".join(f"{t},{2 * t ** 0.34:.6g}\n"
                                                   for t in range(1, 25)))
    (d / "junk.npz").write_bytes(b"PK\x03\x04" + b"\x00" * 50)
    return d


@fuzz(30, cut=st.integers(0, 4000), flips=st.lists(st.tuples(st.integers(0, 10 ** 6),
                                                              st.integers(1, 255)), max_size=6),
      meta=st.sampled_from([None, "", "{", "[]", '{"scene": 1}', '{"runs": 3, "n_runs": 1}']),
      examples=[{"cut": 0, "flips": [], "meta": None}, {"cut": 4000, "flips": [], "meta": "{"}])
def test_result_files(workdir, tmp_path_factory, cut, flips, meta):
    """A result file cut short, with bytes changed, or beside a broken JSON sidecar:
    sim.load_result and sim.load_ensemble give back a result or one line, nothing else."""
    src = (workdir / "run.npz").read_bytes()
    data = bytearray(src[:cut] if cut < len(src) else src)
    for at, x in flips:
        if data:
            data[at % len(data)] ^= x
    d = tmp_path_factory.mktemp("result")
    (d / "r.npz").write_bytes(bytes(data))
    if meta is not None:
        (d / "r.json").write_text(meta)
    one_error(lambda: sim.load_result(d / "r.npz"))
    one_error(lambda: sim.load_ensemble(d / "r.npz"))


WORDS = ["-o", "--force", "--seed", "1", "0", "-1", "2.5", "nan", "inf", "1e400", "x", "",
         "--workers", "1000000", "--checkpoint", "--resume", "--checkpoint-every",
         "--observable", "radius", "energy", "nope", "--models", "bck", "power13,power",
         "bck,nope", "--window", "1:10", "10:1", "--d", "--t", "--R", "--t0", "--R0",
         "--a", "--v0", "--fps", "-q", "--no-figure", "--executor", "serial", "dask://x",
         "--dataset", "--space", "linear", "--lam", "--bundled", "--lookahead"]
PATHS = ["tiny.toml", "run.npz", "run.json", "run", "curve.csv", "junk.npz", "new",
         "new.csv", "new.xyz", "new.gif", "run.csv", "curve.json", "ck.npz", ".", "nodir/x"]
COMMANDS = [["simulate", "tiny.toml"], ["export", "run.npz"], ["fit", "curve.csv"],
            ["theory", "radius"], ["theory", "time"], ["theory", "sticky"],
            ["theory", "scaling"], ["theory", "scales"], ["sweep", "tiny.toml"], []]
argv_lists = st.tuples(st.sampled_from(COMMANDS),
                       st.lists(st.sampled_from(WORDS + PATHS), max_size=8))


@fuzz(25, args=argv_lists, deadline=60, examples=[
    {"args": (["export", "run.npz"], ["-o", "run.csv", "--force"])},   # issue 30
    {"args": (["export", "junk.npz"], ["-o", "new.csv"])},             # issue 30
    {"args": (["simulate", "tiny.toml"], ["-o", "new", "--checkpoint", "junk.npz",
                                          "--resume"])},               # issue 30
    {"args": (["simulate", "tiny.toml"], ["-o", "new", "--workers", "1000000"])},
])
def test_command_lines(workdir, args):
    head, rest = args
    argv = head + rest
    before = {p: p.read_bytes() for p in workdir.rglob("*") if p.is_file()}
    out, err = io.StringIO(), io.StringIO()
    cwd = os.getcwd()
    os.chdir(workdir)
    try:
        with redirect_stdout(out), redirect_stderr(err):
            try:
                rc = shock_cli.main(argv)
            except SystemExit as exc:          # argparse: --help, usage errors
                rc = exc.code
    finally:
        os.chdir(cwd)
    text = err.getvalue()
    assert "Traceback" not in text and rc in (0, 2), (argv, rc, text)
    if rc == 2:
        assert len([ln for ln in text.splitlines() if ln.strip()]) == 1, (argv, text)
    for p, data in before.items():
        if "--force" in argv and p.exists():
            continue                           # replaced on purpose (checked in test 5)
        assert p.exists() and p.read_bytes() == data, (argv, p, "changed")
    for p in set(workdir.rglob("*")) - set(before):   # keep the folder as it was
        if p.is_file():
            p.unlink()


# ---- arrays for the public API --------------------------------------------------------
arrays = st.one_of(
    scalars,
    st.lists(st.floats(), max_size=6),
    st.lists(st.lists(st.floats(-50, 50), min_size=1, max_size=3), max_size=6),
    st.builds(lambda n, d, dt: np.random.default_rng(n).uniform(0, 20, (n, d)).astype(dt),
              st.integers(0, 6), st.integers(1, 4),
              st.sampled_from([float, np.float32, int, np.int8, bool, object])))


def _finite(x):
    a = np.asarray(x, dtype=float)
    assert np.all(np.isfinite(a)), x


# d up to 2e3: beyond it (d ~ 1e13) the BCK kernels are not yet checked (issue 30's
# report); bad values of every kind still come from the sampled list
dims = st.one_of(st.floats(1e-3, 2e3), st.sampled_from(
    [0, -1, float("nan"), float("inf"), "", "2", None, True, [1, 2], [[1], [2, 3]]]))


@fuzz(60, x=arrays, d=dims, examples=[{"x": False, "d": ""},      # found: TypeError
                                          {"x": 8, "d": 1254},      # found: NaN
                                          {"x": 746.0, "d": 707.0},  # found: NaN
                                          {"x": -2.009078623505449e+300, "d": 1.0},
                                          {"x": [], "d": [1, 2]}])   # found: ValueError
def test_theory_bck_functions(x, d):
    """Finite where the function is; the log-time of y = 0 and the time of y = inf are
    -inf and inf by definition (theory.bck's policy), never NaN."""
    for f in (theory.bck_time, theory.bck_radius, theory.bck_log_time,
              theory.bck_radius_from_log_tau, theory.bck_time_scaled):
        r = one_error(lambda: f(x, d))
        if r is not None:
            assert not np.any(np.isnan(np.asarray(r, dtype=float))), (f, x, d, r)


@fuzz(30, pos=arrays, vel=arrays, box=scalars, t=scalars,
      r=st.sampled_from([0.5, 1.0, 0.0, -1, 2, float("nan")]), deadline=60, examples=[
          {"pos": [[1.0, 1.0], [5.0, 5.0]], "vel": [[1, 0], [-1, 0]], "box": 10.0, "t": 3.0,
           "r": 0.5}])
def test_evolve_and_engine(pos, vel, box, t, r):
    res = one_error(lambda: sim.evolve(pos, vel, box=box, t_end=t, restitution=r))
    if res is not None:
        _finite(res.positions)
        _finite(res.velocities)
    eng = one_error(lambda: sim.Engine(pos, vel, box, restitution=r))
    if eng is not None:
        one_error(lambda: eng.run_until(t))
        _finite(eng.view.positions(eng.time))


@fuzz(30, t=arrays, R=arrays, sigma=st.one_of(st.none(), arrays),
      models=st.sampled_from(["bck,power13,power", "power", "crossover", "nope", ""]),
      deadline=60, examples=[{"t": [1.0, 2.0, 3.0, 4.0], "R": [1.0, 1.3, 1.45, 1.6],
                              "sigma": None, "models": "bck,power13,power"}])
def test_compare_models(t, R, sigma, models):
    cmp = one_error(lambda: fitting.compare_models(t, R, sigma, models=models))
    if cmp is not None:
        for f in cmp:
            _finite([v for v, _ in f.params.values()])


TINY_SCENE = sim.Scene(name="tiny", box=30.0, t_end=10.0, n_samples=3, seeds=(1, 2))


@fuzz(30, scene=st.one_of(st.just(TINY_SCENE), values), executor=st.one_of(
          values.filter(lambda v: v is not None), st.tuples(st.none(), st.integers(1, 4))),
      workers=st.one_of(st.none(), scalars), examples=[
          {"scene": TINY_SCENE, "executor": (None, 1), "workers": None},   # found: a
          {"scene": TINY_SCENE, "executor": "serial", "workers": 2},       # deep traceback
          {"scene": {"name": "x"}, "executor": 1, "workers": 0}])
def test_ensemble_arguments(scene, executor, workers):
    """Whatever is passed as the executor (never a real one here), the scene or the
    workers of run_ensemble and run_sweep, it is one line before any run."""
    assert one_error(lambda: sim.run_ensemble(scene, executor=executor,
                                              max_workers=workers)) is None
    assert one_error(lambda: sim.sweep.check_sweep([TINY_SCENE], executor, workers)) is None


# ---- 5. nothing lost: a command twice, interrupted and not, with and without --force --
def _readable_and_complete(p: Path) -> bool:
    """Whether `p` is a complete file of its kind (read by the guarded readers)."""
    from shockbase.readers import read_json, read_npz

    try:
        if p.suffix == ".npz":
            _, meta = read_npz(p, meta=False)
            return meta is None or meta.get("kind") == "checkpoint" or \
                ".partial" in p.name or meta.get("status") == "complete"
        if p.suffix == ".json":
            return isinstance(read_json(p, kind=None), (dict, list))
        if p.suffix == ".csv":
            return bool(load_curves(p))
    except ShockError:
        return False
    return True


command_steps = st.tuples(
    st.sampled_from(["simulate", "simulate-ck", "resume", "export", "export-own"]),
    st.booleans(), st.sampled_from([None, 0, 1, 2]))


@fuzz(8, steps=st.lists(command_steps, min_size=2, max_size=2), deadline=120, examples=[
    {"steps": [("simulate", False, None), ("export-own", True, None)]},    # issue 30
    {"steps": [("simulate-ck", False, 1), ("resume", False, None)]}])   # found: 1/0
def test_nothing_is_lost(tmp_path_factory, steps):
    """Every file that existed before a command is unchanged afterwards, or was
    replaced by a complete file of its kind; a complete result is never replaced by a
    partial one. Interruptions are real signals (SIGTERM) sent during the k-th sample."""
    import signal as sg

    import sim.runner

    d = tmp_path_factory.mktemp("lost")
    (d / "tiny.toml").write_text(TINY.replace("n_samples = 3", "n_samples = 4"))
    argv_of = {
        "simulate": ["simulate", "tiny.toml", "-o", "out", "-q"],
        "simulate-ck": ["simulate", "tiny.toml", "-o", "out", "-q", "--checkpoint", "ck.npz"],
        "resume": ["simulate", "tiny.toml", "-o", "out", "-q", "--checkpoint", "ck.npz",
                   "--resume"],
        "export": ["export", "out.npz", "-o", "curve.csv"],
        "export-own": ["export", "out.npz", "-o", "out.csv"]}
    real_measure = sim.runner.measure
    cwd = os.getcwd()
    os.chdir(d)
    try:
        for what, force, stop in steps:
            calls = []

            def measure(*a, **k):
                calls.append(1)
                if stop is not None and len(calls) == stop + 1:
                    os.kill(os.getpid(), sg.SIGTERM)
                return real_measure(*a, **k)
            sim.runner.measure = measure
            before = {p: p.read_bytes() for p in d.iterdir() if p.is_file()}
            was_complete = (d / "out.npz").exists() and _readable_and_complete(d / "out.npz")
            err = io.StringIO()
            with redirect_stdout(io.StringIO()), redirect_stderr(err):
                rc = shock_cli.main(argv_of[what] + (["--force"] if force else []))
            assert rc in (0, 2, 143), (what, rc, err.getvalue())
            assert "Traceback" not in err.getvalue()
            for p, data in before.items():
                if ".partial." in p.name and not p.exists():
                    # superseded: a complete result of the same scene took its place
                    from shockbase.readers import npz_meta
                    assert npz_meta(d / "out.npz")["status"] == "complete", (what, p)
                    continue
                assert p.exists(), (what, p, "removed")
                if p.read_bytes() != data:
                    assert _readable_and_complete(p), (what, p, "replaced by an incomplete file")
            if was_complete:
                assert _readable_and_complete(d / "out.npz")
    finally:
        sim.runner.measure = real_measure
        os.chdir(cwd)
