"""Compile one kernel module per configuration.

The kernel source (``kernel_template.py``) reads its configuration from module globals,
which Numba freezes as compile-time constants. For each :class:`KernelConfig` we write a
copy of the template with the configuration block generated from the config (dimension,
boundary, the effects' flags) and from the registry's layouts (parameter slots,
counters, flag bits, status codes), into a cache folder, and import it. So an effect
that is off is absent from the machine code, and each configuration has its own Numba
cache file. (Closures built by a factory would do the same but miss Numba's disk cache
in every new process: measured with numba 0.68.1.)
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import re
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import shockbase.env
from shockbase.errors import InputError
from shockbase.frozen import FrozenMap

from . import registry
from .state import BUDGET, CLOCK_OFFSET, CLOCK_T, COUNTERS, FLAG_BITS, STATUS, layout

_TEMPLATE = Path(__file__).with_name("kernel_template.py")
_BLOCK = re.compile(r"# ---- CONFIGURATION.*?# ---- END CONFIGURATION ----", re.S)
_LOADED: dict = {}


@dataclass(frozen=True)
class KernelConfig:
    """What is compiled into a kernel: dimension, boundary and the effects' flags
    (every flag of the registry, at its off value unless an effect set it)."""

    dim: int = 2
    walls: bool = False
    flags: FrozenMap = FrozenMap()
    diagnostics: bool = False       # count pair checks (costs a little; benchmarks only)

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
            registry.kernel_flags(resolved_effects)), diagnostics=bool(diagnostics))

    @property
    def tag(self) -> str:
        bits = "_".join(f"{k.lower()}{_short(v)}" for k, v in self.flags.items())
        return (f"d{self.dim}_{'walls' if self.walls else 'periodic'}_{bits}"
                + ("_diag" if self.diagnostics else ""))

    def constants(self) -> dict:
        """Every generated module constant, name -> value."""
        out = {"DIM": self.dim, "WALLS": self.walls, "DIAGNOSTICS": self.diagnostics}
        out.update(layout(self.dim))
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
        out.update({f"C_{s.upper()}": i for i, s in enumerate(COUNTERS)})
        out["NC_COUNTERS"] = len(COUNTERS)
        out.update({f"B_{k}": i for i, k in enumerate(BUDGET)})
        out.update({f"FL_{k}": v for k, v in FLAG_BITS.items()})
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


def kernel_dir() -> Path:
    """Folder of generated kernel modules: $GRANULAR_SHOCK_KERNEL_DIR, else a per-user
    cache folder, else the temporary folder."""
    env = shockbase.env.getenv("KERNEL_DIR")
    candidates = [Path(env)] if env else []
    candidates.append(Path.home() / ".cache" / "granular-shock" / "kernels")
    candidates.append(Path(tempfile.gettempdir()) / "granular-shock-kernels")
    for c in candidates:
        try:
            c.mkdir(parents=True, exist_ok=True)
            probe = c / f".write-probe-{os.getpid()}"
            probe.write_text("")
            probe.unlink()
            return c
        except OSError:
            continue
    raise OSError("no writable folder for generated kernels; set GRANULAR_SHOCK_KERNEL_DIR")


def source(cfg: KernelConfig) -> str:
    text = _TEMPLATE.read_text()
    lines = ["# ---- CONFIGURATION (generated by sim.core.build) ----"]
    lines += [f"{k} = {v!r}" for k, v in cfg.constants().items()]
    lines.append("# ---- END CONFIGURATION ----")
    out, n = _BLOCK.subn(lambda _: "\n".join(lines), text)
    if n != 1:
        raise RuntimeError("kernel template has no configuration block")
    return out


def load_kernels(cfg: KernelConfig):
    """The kernel module for `cfg` (generated, imported and cached on first use)."""
    if cfg in _LOADED:
        return _LOADED[cfg]
    src = source(cfg)
    digest = hashlib.sha256(src.encode()).hexdigest()[:12]
    name = f"_shock_kernel_{cfg.tag}_{digest}"
    path = kernel_dir() / f"{name}.py"
    # write only when the content differs: Numba's cache checks the file's timestamp
    if not path.exists() or path.read_text() != src:
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(src)
        os.replace(tmp, path)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    _LOADED[cfg] = module
    return module
