"""Compile one kernel module per configuration.

The kernel source (``kernel_template.py``) reads its configuration from module globals,
which Numba freezes as compile-time constants. For each :class:`KernelConfig` we write a
copy of the template with the configuration block generated from the config (dimension,
boundary, the effects' flags) and from the registry's layouts (parameter slots,
counters, flag bits, status codes), into a cache folder, and import it. So an effect
that is off is absent from the machine code, and each configuration has its own Numba
cache file. (Closures built by a factory would do the same but miss Numba's disk cache
in every new process: docs/engine-benchmarks.md, "Design choices".)
"""
from __future__ import annotations

import functools
import hashlib
import importlib.util
import logging
import os
import re
import sys
import tempfile
import threading
import time
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass
from pathlib import Path

import shockbase.env
from shockbase.errors import InputError
from shockbase.frozen import FrozenMap

from . import registry
from .state import CLOCK_OFFSET, CLOCK_T, STATUS, counter_names, flag_bits, layout

_TEMPLATE = Path(__file__).with_name("kernel_template.py")
_BLOCK = re.compile(r"# ---- CONFIGURATION.*?# ---- END CONFIGURATION ----", re.S)
_LOADED: dict = {}
_COMPILED: set = set()      # kernel modules whose entry points this process compiled or loaded


@dataclass(frozen=True)
class KernelConfig:
    """What is compiled into a kernel: dimension, boundary and the effects' flags
    (every flag of the registry, at its off value unless an effect set it)."""

    dim: int = 2
    walls: bool = False
    flags: FrozenMap = FrozenMap()
    diagnostics: bool = False       # count pair checks (costs a little; benchmarks only)
    columns: tuple = ()             # (name, width, hot) of the named effects' columns

    def __post_init__(self):
        if self.dim not in (1, 2, 3):
            raise InputError(f"dim must be 1, 2 or 3, got {self.dim!r}")
        full = {}
        for eff in registry.EFFECTS.values():
            full.update(eff.flags_off)
        unknown = set(self.flags) - set(full)
        if unknown:
            raise ValueError(f"unknown kernel flag(s) {sorted(unknown)}")
        full.update(self.flags)
        object.__setattr__(self, "flags", FrozenMap(full))

    @classmethod
    def for_effects(cls, dim, walls, resolved_effects, diagnostics=False) -> "KernelConfig":
        return cls(dim=dim, walls=bool(walls), flags=FrozenMap(
            registry.kernel_flags(resolved_effects)), diagnostics=bool(diagnostics),
            columns=registry.active_columns(tuple(resolved_effects), dim))

    @property
    def tag(self) -> str:
        # the flag of an effect that owns columns appears only when it is on, so the
        # tags (checkpoints name them) of configurations without it are those they had
        # before the effect existed
        owners = {f for eff in registry.EFFECTS.values() if eff.columns
                  for f in eff.flags_off}
        bits = "_".join(f"{k.lower()}{_short(v)}" for k, v in self.flags.items()
                        if not (k in owners and v == self._off(k)))
        return (f"d{self.dim}_{'walls' if self.walls else 'periodic'}_{bits}"
                + ("_diag" if self.diagnostics else ""))

    @staticmethod
    def _off(flag):
        for eff in registry.EFFECTS.values():
            if flag in eff.flags_off:
                return eff.flags_off[flag]
        raise KeyError(flag)

    def constants(self) -> dict:
        """Every generated module constant, name -> value."""
        out = {"DIM": self.dim, "WALLS": self.walls, "DIAGNOSTICS": self.diagnostics}
        for name in registry.all_column_names():
            out[f"F_{name}"], out[f"E_{name}"] = -1, 0
        out.update(layout(self.dim, self.columns))
        codes = registry.flag_codes()
        for flag, value in self.flags.items():
            if isinstance(value, str):
                for i, v in enumerate(codes[flag]):
                    out[f"{flag}_{v.upper()}"] = i
                out[flag] = codes[flag].index(value)
            else:
                out[flag] = value
        fslots, islots = registry.slot_layout()
        out.update({f"P_{s}": i for i, s in enumerate(fslots)})
        out["NP"] = len(fslots)
        out.update({f"Q_{s}": i for i, s in enumerate(islots)})
        out["NQ"] = len(islots)
        counters = counter_names()
        out.update({f"C_{s.upper()}": i for i, s in enumerate(counters)})
        out["NC_COUNTERS"] = len(counters)
        out.update({f"FL_{k}": v for k, v in flag_bits().items()})
        out.update({f"X_{eff}_{arr.name}".upper(): i
                    for i, (eff, arr) in enumerate(registry.state_arrays())})
        out.update({f"ST_{k}": v for k, v in STATUS.items()})
        out["CLOCK_T"], out["CLOCK_OFFSET"] = CLOCK_T, CLOCK_OFFSET
        for eff in registry.EFFECTS.values():
            for name, value in eff.constants.items():
                if name in out:
                    raise ValueError(f"kernel constant {name} of effect {eff.name!r} "
                                     "is defined twice")
                out[name] = value
        return out


def _short(v):
    if isinstance(v, bool):
        return int(v)
    return v


KERNEL_DIR_ENV = "SHOCK_KERNEL_DIR"   # GRANULAR_SHOCK_KERNEL_DIR: deprecated, still read


def kernel_dir() -> Path:
    """Folder of generated kernel modules and their Numba cache (``__pycache__`` in it):
    $SHOCK_KERNEL_DIR, else ~/.cache/granular-shock/kernels, else a private
    folder of this user in the temporary folder (``granular-shock-kernels-<uid>``).

    The modules are imported and Numba unpickles its cache index, so whoever can write
    the folder decides what code runs. As ssh checks its keys, a folder is used only
    if it is this user's and no one else can write it or replace it
    (:func:`_unsafe_because`); folders it creates are made with mode 0700. An unsafe
    $SHOCK_KERNEL_DIR, or no safe folder at all, is refused in one line (InputError)
    that says to set $SHOCK_KERNEL_DIR."""
    env = shockbase.env.getenv("KERNEL_DIR")
    if env:
        path, why = _prepare_private_dir(Path(env).expanduser())
        if why:
            raise InputError(f"{KERNEL_DIR_ENV}={env}: {why}; set it to a folder you own "
                             "that no one else can write (chmod 700)")
        return path
    tried = []
    uid = os.geteuid() if hasattr(os, "geteuid") else None
    for cand in (Path.home() / ".cache" / "granular-shock" / "kernels",
                 Path(tempfile.gettempdir()) / f"granular-shock-kernels-{uid}"):
        path, why = _prepare_private_dir(cand)
        if why is None:
            return path
        tried.append(f"{cand}: {why}")
    raise InputError("no safe folder for generated kernels (" + "; ".join(tried) +
                     f"); set {KERNEL_DIR_ENV} to a folder you own that no one else can "
                     "write (chmod 700)")


def _prepare_private_dir(path: Path):
    """(folder, None) when `path` is, or was now made (mode 0700, missing parents too),
    a folder safe for code (:func:`_unsafe_because`) that can be written, with its
    ``__pycache__`` likewise; else (path, why not)."""
    try:
        _mkdirs_private(path)
        why = _unsafe_because(path)
        if why:
            return path, why
        _mkdirs_private(path / "__pycache__")     # Numba's cache index is unpickled
        why = _unsafe_because(path / "__pycache__")
        if why:
            return path, why
        probe = path / f".write-probe-{os.getpid()}"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        return path, f"cannot be used ({exc.strerror or exc})"
    return path, None


def _mkdirs_private(path: Path) -> None:
    """Create `path` and its missing parents with mode 0700 (os.mkdir is atomic: a folder
    someone else made first is kept, and then found by :func:`_unsafe_because`)."""
    missing = []
    p = path
    while not os.path.lexists(p) and p != p.parent:
        missing.append(p)
        p = p.parent
    for p in reversed(missing):
        try:
            os.mkdir(p, 0o700)
        except FileExistsError:
            pass


def _unsafe_because(path: Path) -> str | None:
    """Why code in `path` could be someone else's, or None: `path` must be a real folder
    (not a link) owned by this user with no write permission for group or others, and
    every folder above it owned by this user or root and not writable by others (a
    shared folder such as /tmp only with its sticky bit, so no one else can rename or
    replace what is in it)."""
    if not hasattr(os, "geteuid"):      # pragma: no cover - no POSIX owners (Windows)
        return None
    import stat

    uid = os.geteuid()
    st = os.lstat(path)
    if stat.S_ISLNK(st.st_mode):
        return "is a symbolic link"
    if not stat.S_ISDIR(st.st_mode):
        return "is not a folder"
    if st.st_uid != uid:
        return f"is owned by user {st.st_uid}, not by you ({uid})"
    if st.st_mode & 0o022:
        return f"can be written by others (mode {stat.S_IMODE(st.st_mode):04o})"
    for parent in Path(os.path.realpath(path)).parents:
        ps = os.stat(parent)
        if ps.st_uid not in (uid, 0):
            return f"its parent {parent} is owned by user {ps.st_uid}"
        if ps.st_mode & 0o022 and not ps.st_mode & stat.S_ISVTX:
            return (f"its parent {parent} can be written by others (mode "
                    f"{stat.S_IMODE(ps.st_mode):04o}, no sticky bit)")
    return None


def missing_branches(text: str) -> list[str]:
    """The values of string-valued kernel flags (restitution laws, hopping schedules)
    that have no branch ``FLAG == FLAG_VALUE`` in the kernel source `text`: a value
    without its branch would fall through to another value's code."""
    missing = []
    for flag, values in registry.flag_codes().items():
        for v in values:
            if not re.search(rf"\b{flag} == {flag}_{v.upper()}\b", text):
                missing.append(f"{flag} = {v!r}")
    return missing


def configuration_block(cfg: KernelConfig) -> str:
    """The generated configuration block of `cfg`: every constant the kernel reads. The
    template holds the block of the default configuration (2D, periodic, no effect), so
    that it reads, lints and type-checks as a module; ``python -m sim.core.build``
    rewrites it (a test checks that it is current)."""
    lines = ["# ---- CONFIGURATION (generated by sim.core.build; the template's is the "
             "default) ----"]
    lines += [f"{k} = {v!r}" for k, v in cfg.constants().items()]
    lines.append("# ---- END CONFIGURATION ----")
    return "\n".join(lines)


def template_block() -> str:
    """The configuration block the template holds now."""
    match = _BLOCK.search(_TEMPLATE.read_text())
    if match is None:
        raise RuntimeError("kernel template has no configuration block")
    return match.group(0)


def write_template_block() -> None:
    """Rewrite the template's configuration block with the default configuration's."""
    import sim  # noqa: F401  (registers the effects, whose constants the block holds)

    text = _TEMPLATE.read_text()
    _TEMPLATE.write_text(_BLOCK.sub(lambda _: configuration_block(KernelConfig()), text,
                                    count=1))


def source(cfg: KernelConfig) -> str:
    text = _TEMPLATE.read_text()
    missing = missing_branches(text)
    if missing:
        raise RuntimeError("the kernel template has no branch for "
                           + ", ".join(missing) + " (every value a registered effect can "
                           "set needs its own branch)")
    out, n = _BLOCK.subn(lambda _: configuration_block(cfg), text)
    if n != 1:
        raise RuntimeError("kernel template has no configuration block")
    return out


# generated kernel modules kept in the kernel folder; older ones (by last use) are
# pruned with their Numba cache when a new one is written
KEEP_KERNELS = 64
LOG = logging.getLogger("granular_shock.kernels")
HEARTBEAT_S = 8.0       # a compilation under way says so at least this often (seconds)


def cached_kernels(folder=None) -> list[Path]:
    """The generated kernel modules in the kernel folder, most recently used first."""
    folder = kernel_dir() if folder is None else Path(folder)
    mods = list(folder.glob("_shock_kernel_*.py"))
    return sorted(mods, key=lambda p: p.stat().st_mtime, reverse=True)


def numba_cache_dirs(folder) -> list[Path]:
    """Where Numba keeps the compiled code of the modules in `folder`: its
    ``__pycache__``, and, when $NUMBA_CACHE_DIR is set, Numba's folder for `folder`
    under it (which Numba then uses instead)."""
    folder = Path(folder)
    dirs = [folder / "__pycache__"]
    from numba.core import caching, config

    if config.CACHE_DIR:
        sub = caching._CacheLocator.get_suitable_cache_subpath(str(folder / "k.py"))
        dirs.append(Path(config.CACHE_DIR) / sub)
    return dirs


def is_compiled(name: str, folder=None) -> bool:
    """Whether the kernel module `name` in the kernel folder has compiled code in
    Numba's cache (an index file of one of its functions)."""
    folder = kernel_dir() if folder is None else Path(folder)
    return any(any(d.glob(f"{name}.*.nbi")) for d in numba_cache_dirs(folder))


def remove_kernels(paths) -> int:
    """Delete generated kernel modules, their compile locks and their Numba cache files;
    returns how many files went."""
    gone = 0
    for path in paths:
        path = Path(path)
        cache = [f for d in numba_cache_dirs(path.parent) for f in d.glob(f"{path.stem}.*")]
        for f in [path, path.with_suffix(".lock"), *cache]:
            try:
                f.unlink()
                gone += 1
            except FileNotFoundError:
                pass
    return gone


def clear_cache() -> int:
    """Delete every generated kernel module and its Numba cache (``shock cache clear``);
    they are rebuilt on next use. Returns the number of files deleted."""
    return remove_kernels(cached_kernels())


def load_kernels(cfg: KernelConfig):
    """The kernel module for `cfg` (generated and imported on first use in this process;
    its functions are compiled by :func:`compile_entry_points`, the engine's first
    step)."""
    if cfg not in _LOADED:
        _LOADED[cfg] = _load(cfg)
    for names in _RECORDERS:
        names.append(_LOADED[cfg].__name__)
    return _LOADED[cfg]


_RECORDERS: list = []


@contextmanager
def recording():
    """A list that collects the names of the kernel modules loaded in the block (e.g.
    by the engines a scene builds)."""
    names: list = []
    _RECORDERS.append(names)
    try:
        yield names
    finally:
        _RECORDERS.remove(names)


@functools.lru_cache(maxsize=1)
def source_digest() -> str:
    """A digest of what every generated kernel module depends on besides its own
    configuration: the template and the registry's constants (the default
    configuration's source holds both). A kernel module's name changes with it."""
    return hashlib.sha256(source(KernelConfig()).encode()).hexdigest()[:12]


def _load(cfg: KernelConfig):
    src = source(cfg)
    digest = hashlib.sha256(src.encode()).hexdigest()[:12]
    name = f"_shock_kernel_{cfg.tag}_{digest}"
    folder = kernel_dir()
    path = folder / f"{name}.py"
    # write only when the content differs: Numba's cache checks the file's timestamp
    if not path.exists() or path.read_text() != src:
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(src)
        os.replace(tmp, path)
        remove_kernels(cached_kernels(folder)[KEEP_KERNELS:])
    else:
        os.utime(path, None)             # most recently used (pruning keeps it)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


class CompileBusy(Exception):
    """Raised by :func:`compile_entry_points` inside :func:`ahead` when another process
    is compiling the same kernel module."""


_AHEAD: list = []


@contextmanager
def ahead():
    """Compilation ahead of need (sim.precompile): in the block, a kernel that another
    process is compiling raises :class:`CompileBusy` instead of waiting for it."""
    _AHEAD.append(True)
    try:
        yield
    finally:
        _AHEAD.pop()


@contextmanager
def _compile_lock(path: Path, wait: bool = True):
    """An exclusive lock on `path` (flock) for as long as the block runs: the
    processes that need the same kernel compile it one at a time, so the second finds
    the first's cache instead of compiling it again and writing the same cache files.
    wait=False: CompileBusy if another process holds it."""
    try:
        import fcntl
    except ImportError:                  # pragma: no cover - no flock (Windows)
        yield
        return
    with open(path, "a") as fh:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
        except BlockingIOError:
            raise CompileBusy(path.stem) from None
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def compile_entry_points(cfg: KernelConfig, module, calls) -> bool:
    """Compile the kernel `module`'s entry points, or load them from Numba's cache, for
    the argument values of `calls` ((dispatcher, args) pairs), before any of them runs.
    Processes that need the same module wait for each other (one compiles, the rest
    load its cache; inside :func:`ahead`, CompileBusy instead of waiting). A module
    compiled for the first time is announced on the logger ``granular_shock.kernels``
    in one line before (which configuration, about how long) and one after (how long
    it took); the CLI prints them on stderr. Returns whether this call compiled it."""
    if module.__name__ in _COMPILED:
        return False
    from numba import typeof

    folder = Path(module.__file__).parent
    with _compile_lock(folder / f"{module.__name__}.lock", wait=not _AHEAD):
        fresh = not is_compiled(module.__name__, folder)
        t0 = time.perf_counter()
        if fresh:
            LOG.info("compiling the event-driven kernel for %s (first use of this "
                     "configuration: about a minute; cached in %s)", cfg.tag, folder)
        with heartbeat(f"compiling the kernel for {cfg.tag}") if fresh else nullcontext():
            for fn, args in calls:
                fn.compile(tuple(typeof(a) for a in args))
        if fresh:
            LOG.info("compiled the kernel for %s in %.0f s", cfg.tag,
                     time.perf_counter() - t0)
    _COMPILED.add(module.__name__)
    return fresh


@contextmanager
def heartbeat(what: str, every: float | None = None):
    """Within the block, log "still <what> (N s)" on ``granular_shock.kernels`` every
    `every` seconds (default :data:`HEARTBEAT_S`), so that a long compilation is never
    a silence: the line comes from a thread, as Numba holds this one."""
    every = HEARTBEAT_S if every is None else float(every)
    stop = threading.Event()
    t0 = time.perf_counter()

    def beat():
        while not stop.wait(every):
            LOG.info("still %s (%.0f s)", what, time.perf_counter() - t0)

    thread = threading.Thread(target=beat, name="shock-heartbeat", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()


def announce_on_stderr() -> None:
    """Print the kernels' compilation notices (logger ``granular_shock.kernels``) on
    stderr, one line each, prefixed "shock: " (the CLI's, unless -q; its worker
    processes' too)."""
    class Stderr(logging.StreamHandler):
        """Writes to the sys.stderr of the moment (it may be replaced after set-up)."""
        stream = property(lambda self: sys.stderr, lambda self, value: None)

    if not LOG.handlers:
        handler = Stderr()
        handler.setFormatter(logging.Formatter("shock: %(message)s"))
        LOG.addHandler(handler)
        LOG.setLevel(logging.INFO)
        LOG.propagate = False


def announcing() -> bool:
    """Whether this process prints the compilation notices (:func:`announce_on_stderr`)."""
    return bool(LOG.handlers) and LOG.isEnabledFor(logging.INFO)


if __name__ == "__main__":
    write_template_block()
