"""The effect registry: the contract between an optional effect and the engine.

An effect (ambient temperature, hopping, a restitution law, several impulse points, ...)
is one :class:`Effect` entry, registered once (the entries are in :mod:`sim.effects`).
The entry says everything the rest of the code needs to know:

* its ``name`` and ``params`` (:class:`Param`: default, unit, allowed values, and whether
  the parameter belongs to a scene, to the engine, or to both);
* which dimensions it is defined for;
* the compile-time kernel flags it sets (``flags``), with their "off" values
  (``flags_off``): a flag that is off removes the effect's branch from the machine code;
* the kernel parameter slots it fills (``float_slots``/``int_slots``: slot name ->
  function of the validated parameters and the core parameters);
* numerical constants its kernel branch uses (``constants``: written into the generated
  kernel module, so the Python side and the kernel read one definition);
* the state it owns beyond the particle rows (``arrays``: :class:`StateArray`, in the
  kernel as ``S.x[X_<EFFECT>_<NAME>]``, empty unless the effect is named), its counters
  (``counters``), particle flag bits (``flag_bits``), how far its kernel code looks
  around a particle in cells (``cells_reach``), whether it removes particles
  (``removes``) and its read-back of the state (``readout``, e.g. the momentum
  budget's), so that the engine core names no effect;
* the per-particle columns it adds to the kernel's particle rows (``columns``:
  :class:`Column`; present only when the effect is named, so a scene without it has the
  same rows, and the same machine code, as before the effect existed);
* cross-checks against the core parameters (``check``) and, for scene-level effects,
  how it changes the initial state (``prepare``; used by :mod:`sim.initial`).

The same :func:`resolve` validates an effect for a :class:`~sim.scene.Scene` and for an
:class:`~sim.core.engine.Engine`, so the two can never disagree. The core never imports
the entries: :mod:`sim` imports :mod:`sim.effects`, which registers them here.

Adding an effect: one entry in :mod:`sim.effects` and, if it changes the dynamics, its
branch in the kernel template under the flag it sets (docs/architecture.md). A
scene-level effect (parameters and a ``prepare``, no kernel parts) can also be
registered from a script (:func:`register`; examples/add_an_effect.py).
"""
from __future__ import annotations

import pickle
import threading
from dataclasses import dataclass, field
from typing import Any, Callable

from shockbase import checks
from shockbase.errors import InputError
from shockbase.frozen import FrozenMap

__all__ = ["Param", "Column", "StateArray", "Effect", "register", "seal_package_effects",
           "shipped", "install", "EFFECTS", "resolve", "kernel_flags",
           "flag_codes", "slot_layout", "active_columns", "CORE_FLOAT_SLOTS",
           "CORE_INT_SLOTS"]


@dataclass(frozen=True)
class Param:
    """One parameter of an effect.

    kind: "real", "int", "choice" (one of `choices`), "points" (a list of points given as
    fractions of the box), "vector" (a list of finite reals) or "per_particle" (an (N,)
    or (N, k) array, engine level only; required unless its default is "optional", in
    which case the effect's column fill decides what a missing array means).
    level: "both" (scene and engine), "scene" (only in a scene; e.g. the temperature
    from which a scene builds particle types) or "engine" (only at the engine).
    """

    name: str
    default: Any
    unit: str
    doc: str
    kind: str = "real"
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple = ()
    level: str = "both"
    flag_bit: str | None = None     # per_particle: the particle flag set where it is != 0

    def check(self, value, where: str):
        if isinstance(self.default, str) and value == self.default and \
                self.kind in ("real", "int"):
            return value                 # a named default ("auto"), resolved by the effect
        if self.kind == "real":
            return checks.real(value, self.name, lo=self.lo, hi=self.hi,
                               lo_open=self.lo_open, hi_open=self.hi_open, where=where)
        if self.kind == "int":
            return checks.integer(value, self.name, lo=self.lo, hi=self.hi, where=where)
        if self.kind == "choice":
            return checks.choice(value, self.name, self.choices, where=where)
        if self.kind == "points":
            if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
                raise InputError(f"{where}{self.name} must be a list of points, got {value!r}")
            return tuple(tuple(checks.real(x, f"{self.name}[{i}]", lo=0.0, hi=1.0,
                                           hi_open=True, where=where) for x in pt)
                         for i, pt in enumerate(value))
        if self.kind == "vector":
            if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
                raise InputError(f"{where}{self.name} must be a list of numbers, got {value!r}")
            return tuple(checks.real(x, f"{self.name}[{i}]", where=where)
                         for i, x in enumerate(value))
        if self.kind == "per_particle":
            return value
        raise AssertionError(self.kind)


@dataclass(frozen=True)
class Column:
    """A per-particle quantity an effect keeps in the kernel's particle rows.

    name: the kernel reads it through the generated constants ``F_<NAME>`` (its first
    column in the hot rows ``F``, -1 if it is not there) and ``E_<NAME>`` (in the cold
    rows ``E``); ``width`` columns follow (an int, or a function of the dimension, e.g.
    the angular velocity: 1 in 2D, 3 in 3D). ``hot``: read for every neighbour in the
    pair scan, so it goes into the 64-byte row next to the position if there is room.
    ``fill(params, n, dim)``: its initial (n, width) values in the caller's order from
    the effect's engine-level parameters (per-particle arrays included). Read back in
    the caller's order by ``Engine.column(name)`` / ``StateView.column(name)``, and
    saved in checkpoints with the rows.
    """

    name: str
    doc: str
    fill: Callable[[dict, int, int], Any]
    width: Any = 1
    hot: bool = False

    def width_for(self, dim: int) -> int:
        return int(self.width(dim) if callable(self.width) else self.width)


@dataclass(frozen=True)
class StateArray:
    """An array of kernel state an effect owns (not a per-particle row column): in the
    kernel ``S.x[X_<EFFECT>_<NAME>]``. ``shape(ctx)``: its shape when the effect is
    named, from ctx = {"n", "dim", "box", "walls", "params"} (the effect's resolved
    engine-level parameters); otherwise it is empty (its first axis 0). ``fill``: its
    value at allocation. Checkpoints save it as ``x.<effect>.<name>``."""

    name: str
    doc: str
    shape: Callable[[dict], tuple]
    dtype: str = "float64"
    fill: float = 0

    def empty_shape(self, ctx) -> tuple:
        shape = tuple(self.shape(ctx))
        return (0,) + shape[1:]


@dataclass(frozen=True)
class Effect:
    """One optional effect (see the module docstring)."""

    name: str
    doc: str
    params: tuple = ()
    dims: tuple = (1, 2, 3)
    level: str = "both"                 # "scene": only a Scene can name it
    flags_off: dict = field(default_factory=dict)
    flags: Callable[[dict], dict] | None = None
    flag_values: dict = field(default_factory=dict)   # string flag -> values it may set
    float_slots: dict = field(default_factory=dict)
    int_slots: dict = field(default_factory=dict)
    check: Callable[[dict, dict], None] | None = None
    prepare: Callable | None = None     # scene level: (scene, initial, rng) -> initial
    constants: dict = field(default_factory=dict)     # extra kernel constants (numbers)
    columns: tuple = ()                 # Column entries: per-particle state it owns
    conflicts: tuple = ()               # effects it cannot be combined with (yet)
    arrays: tuple = ()                  # StateArray entries: state it owns
    counters: tuple = ()                # (name, doc): kernel counters it adds (public)
    flag_bits: tuple = ()               # names of the particle flag bits it adds
    cells_reach: int = 1                # its kernel code reads cells this far around
    removes: bool = False               # it takes particles out of the system
    readout: dict = field(default_factory=dict)   # name -> fn(engine, *args)
    # scene level, an effect that sets the particles' sizes: count_for_phi(params, dim,
    # box, phi) -> the number of background particles that give packing fraction phi;
    # draw_diameters(params, dim, n, rng) -> their (n,) diameters (sim.initial packs
    # them, largest first)
    count_for_phi: Callable | None = None
    draw_diameters: Callable | None = None

    def param(self, name) -> Param:
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError(name)

    def defaults(self, level="scene") -> dict:
        return {p.name: p.default for p in self.params if p.level in ("both", level)}


EFFECTS: dict[str, Effect] = {}

# core parameter slots (always present) and how they are named in the kernel:
# P_<NAME> for floats, Q_<NAME> for ints
CORE_FLOAT_SLOTS = ("BOX", "R", "DELTA", "REBASE", "COLLAPSE_GAP")
CORE_INT_SLOTS = ("NC", "COLLAPSE_COUNT")


_PACKAGE: set = set()      # the package's own effects (sim.effects), once sealed
_LOCK = threading.Lock()   # a Dask worker may install shipped entries from two threads

# what only the package can add: parts of the kernel (a flag needs its branch in the
# kernel template; slots, columns, arrays, counters, bits and constants change the
# layout of every kernel) and the engine's read-back of them
_KERNEL_PARTS = ("flags_off", "flags", "flag_values", "float_slots", "int_slots",
                 "constants", "columns", "arrays", "counters", "flag_bits", "readout")
_HOW_TO = ('docs/architecture.md, "How to add an effect"')


def register(effect: Effect, *, replace: bool = False) -> Effect:
    """Add `effect` to the registry (and return it).

    The package's entries (:mod:`sim.effects`) may set kernel flags, slots, columns and
    state. An entry registered from outside the package (a script, a notebook, after
    ``import sim``) must be a scene-level effect (``level="scene"``: parameters and a
    ``prepare(scene, initial, rng)`` that changes the initial state, no kernel parts),
    so it compiles no new kernel, and its functions must be picklable (defined at
    module level), because ensembles send it to their worker processes with each task
    (:func:`shipped`). A name that is taken is refused, unless ``replace=True`` for an
    entry registered from outside (a notebook cell run again); the package's names
    are never replaced."""
    if not isinstance(effect, Effect):
        raise InputError(f"register takes an Effect entry, got a {type(effect).__name__}")
    name = effect.name
    if not isinstance(name, str) or not name.isidentifier() or name != name.lower():
        raise InputError(f"an effect's name is a lower-case identifier (a TOML key "
                         f"[effects.NAME]), got {name!r}")
    if name in _PACKAGE:
        raise InputError(f"effect {name!r} is one of the toolkit's (sim.effects); give "
                         "yours another name")
    if name in EFFECTS and not (replace and _PACKAGE):
        raise InputError(f"effect {name!r} is registered already; pass replace=True to "
                         "redefine it (e.g. when a notebook cell runs again)")
    if _PACKAGE:
        _check_outside(effect)
    for flag, off in effect.flags_off.items():
        for other in EFFECTS.values():
            if flag in other.flags_off and other.flags_off[flag] != off:
                raise ValueError(f"effects {other.name!r} and {effect.name!r} disagree on "
                                 f"the off value of kernel flag {flag}")
    with _LOCK:
        EFFECTS[name] = effect
    return effect


def _check_outside(effect: Effect) -> None:
    """An entry registered from outside the package: scene level, no kernel parts,
    picklable (see :func:`register`)."""
    name = effect.name
    if effect.level != "scene":
        raise InputError(f"effect {name!r}: an effect registered from outside the "
                         "package is a scene-level one (level=\"scene\": its prepare "
                         f"changes the initial state); one that changes the dynamics "
                         f"needs a kernel branch inside the package ({_HOW_TO})")
    parts = [part for part in _KERNEL_PARTS if getattr(effect, part)]
    if parts or effect.removes or effect.cells_reach != 1:
        parts += ["removes"] * effect.removes + ["cells_reach"] * (effect.cells_reach != 1)
        raise InputError(f"effect {name!r} sets kernel parts ({', '.join(parts)}); "
                         "from outside the package only a scene-level effect (params and "
                         f"prepare) can be registered: a kernel branch goes into the "
                         f"package ({_HOW_TO})")
    try:
        pickle.dumps(effect)
    except (pickle.PicklingError, AttributeError, TypeError) as exc:
        raise InputError(f"effect {name!r} cannot be sent to worker processes: define "
                         "its functions (prepare, check, ...) at module level, not as "
                         f"lambdas or nested functions ({type(exc).__name__}: {exc})"
                         ) from None


def seal_package_effects() -> None:
    """Mark the entries registered so far as the package's own (sim.effects calls it
    once, after its last entry): later entries come from outside (:func:`register`)."""
    _PACKAGE.update(EFFECTS)


def shipped(names) -> tuple:
    """The entries among `names` registered from outside the package, in registration
    order: what a worker process needs besides ``import sim`` to run a scene that
    names them (:func:`install` there)."""
    return tuple(eff for eff in EFFECTS.values() if eff.name in names
                 and eff.name not in _PACKAGE)


def install(entries) -> None:
    """In a worker process: put the shipped `entries` (:func:`shipped`) into the
    registry, replacing an older definition of the same name (a long-lived Dask worker
    may have one from an earlier task), so that the task runs with the definition its
    scene was made with."""
    for eff in entries:
        if eff.name in _PACKAGE:
            raise InputError(f"effect {eff.name!r} is one of the toolkit's; a shipped "
                             "entry cannot replace it")
        with _LOCK:
            EFFECTS[eff.name] = eff


def resolve(effects, *, level: str, dim: int, core: dict, where: str = "effects."):
    """Validate `effects` (mapping name -> mapping of parameters) for a scene
    (``level="scene"``) or an engine (``level="engine"``): unknown names and keys,
    values, dimensions, cross-checks against `core` (restitution, delta, ...) and two
    effects setting the same kernel flag. Returns a FrozenMap name -> FrozenMap of the
    parameters with defaults filled in (in registration order); per-particle arrays are
    left out (the engine checks and applies them)."""
    if effects is None:
        return FrozenMap()
    if not hasattr(effects, "items"):
        raise InputError(f"effects must be a table of effect tables, got {effects!r}")
    out = {}
    for name, params in effects.items():
        if name not in EFFECTS:
            raise InputError(f"unknown effect {name!r}; known: {', '.join(sorted(EFFECTS))}")
        eff = EFFECTS[name]
        here = f"{where}{name}."
        if level == "engine" and eff.level == "scene":
            raise InputError(f"effect {name!r} belongs to a scene (sim.Scene), not to the "
                             "engine")
        if level == "scene" and eff.level == "engine":
            raise InputError(f"{name!r} belongs to the engine, not to a scene's effects "
                             "(a scene gets it by recording an observable that needs it)")
        if dim not in eff.dims:
            raise InputError(f"effect {name!r} is defined for dim = "
                             f"{' or '.join(map(str, eff.dims))}, not dim = {dim}")
        if params is None:
            params = {}
        if not hasattr(params, "items"):
            raise InputError(f"{where}{name} must be a table of parameters, got {params!r}")
        allowed = {p.name: p for p in eff.params if p.level in ("both", level)}
        bad = set(params) - set(allowed)
        if bad:
            raise InputError(f"unknown key(s) {', '.join(sorted(bad))} for effect {name!r}; "
                             f"known: {', '.join(allowed) or 'none'}")
        vals = {}
        for pname, p in allowed.items():
            if p.kind == "per_particle":
                if pname not in params and p.default != "optional":
                    raise InputError(f"{here}{pname} is required at the engine level "
                                     f"({p.doc})")
                continue                 # arrays are checked and applied by the engine
            if pname in params:
                vals[pname] = p.check(params[pname], here)
            elif p.default is None:
                raise InputError(f"{here}{pname} is required ({p.doc})")
            else:
                vals[pname] = p.default
        if eff.check is not None:
            eff.check(vals, core)
        out[name] = vals
    ordered = {k: out[k] for k in EFFECTS if k in out}
    for name in ordered:
        for other in EFFECTS[name].conflicts:
            if other in ordered:
                raise InputError(f"effects {name!r} and {other!r} cannot be combined yet "
                                 "(docs/effects.md, limitations)")
    kernel_flags(ordered)                          # raises on a conflict
    return FrozenMap({k: FrozenMap(v) for k, v in ordered.items()})


def kernel_flags(resolved) -> dict:
    """The compile-time flags for resolved effects: every registered flag at its off
    value, then the flags of the named effects. Two effects may not set one flag."""
    flags = {}
    for eff in EFFECTS.values():
        flags.update(eff.flags_off)
    setter = {}
    for name, params in resolved.items():
        eff = EFFECTS[name]
        if eff.flags is None:
            continue
        for flag, value in eff.flags(dict(params)).items():
            if flag in setter:
                raise InputError(f"effects {setter[flag]!r} and {name!r} both set the kernel "
                                 f"flag {flag} (e.g. two restitution laws); name only one")
            setter[flag] = name
            flags[flag] = value
    return flags


def flag_codes() -> dict:
    """For each string-valued flag, its values in a fixed order (the off value first,
    then the values the registered effects declare in ``flag_values``): the kernel sees
    ``FLAG == FLAG_VALUE`` integer constants."""
    codes = {}
    for eff in EFFECTS.values():
        for flag, off in eff.flags_off.items():
            if isinstance(off, str):
                codes.setdefault(flag, [off])
    for eff in EFFECTS.values():
        for flag, values in eff.flag_values.items():
            for v in values:
                if v not in codes.setdefault(flag, []):
                    codes[flag].append(v)
    return codes


def active_columns(effect_names, dim: int) -> tuple:
    """(name, width, hot) of every column the named effects own, in registration order
    (the kernel's particle rows get exactly these beside the core's)."""
    out = []
    for eff in EFFECTS.values():
        if eff.name in effect_names:
            out += [(c.name, c.width_for(dim), c.hot) for c in eff.columns]
    return tuple(out)


def state_arrays() -> tuple:
    """(effect name, StateArray) of every registered effect, in the order of the
    kernel's tuple ``S.x`` (registration order)."""
    return tuple((eff.name, a) for eff in EFFECTS.values() for a in eff.arrays)


def effect_counters() -> tuple:
    """(name, doc) of every registered effect's counters, in registration order (they
    follow the core's in the kernel's counter array)."""
    return tuple(c for eff in EFFECTS.values() for c in eff.counters)


def effect_flag_bits() -> tuple:
    """Names of every registered effect's particle flag bits, in registration order
    (their bits follow the core's)."""
    return tuple(b for eff in EFFECTS.values() for b in eff.flag_bits)


def all_column_names() -> tuple:
    """Names of every registered effect's columns (their constants exist in every
    kernel, -1 where the column is absent, so a branch under an off flag compiles)."""
    return tuple(c.name for eff in EFFECTS.values() for c in eff.columns)


def slot_layout() -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(float slot names, int slot names): the core's, then every registered effect's in
    registration order. Names are <EFFECT>_<SLOT>, upper case."""
    fl = list(CORE_FLOAT_SLOTS)
    il = list(CORE_INT_SLOTS)
    for eff in EFFECTS.values():
        fl += [f"{eff.name}_{s}".upper() for s in eff.float_slots]
        il += [f"{eff.name}_{s}".upper() for s in eff.int_slots]
    return tuple(fl), tuple(il)


def slot_values(resolved, core: dict) -> tuple[dict, dict]:
    """Values of the effects' slots for resolved effects (unnamed effects: 0)."""
    fv, iv = {}, {}
    for name, params in resolved.items():
        eff = EFFECTS[name]
        for s, fn in eff.float_slots.items():
            fv[f"{name}_{s}".upper()] = float(fn(dict(params), core))
        for s, fn in eff.int_slots.items():
            iv[f"{name}_{s}".upper()] = int(fn(dict(params), core))
    return fv, iv
