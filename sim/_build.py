"""Compile one kernel module per configuration.

The kernel source (``_kernel_template.py``) reads its configuration from module globals,
which Numba freezes as compile-time constants. For each configuration we write a copy
of the template with its configuration block replaced into a cache folder and import it,
so an effect that is off is absent from the machine code and each configuration has its
own Numba cache file.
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

_TEMPLATE = Path(__file__).with_name("_kernel_template.py")
_BLOCK = re.compile(r"# ---- CONFIGURATION.*?# ---- END CONFIGURATION ----", re.S)
_LOADED: dict = {}


@dataclass(frozen=True)
class KernelConfig:
    """What is compiled into a kernel. Everything here is a compile-time constant."""

    dim: int = 2
    walls: bool = False
    types: bool = False
    hopping: bool = False
    law: int = 0  # 0: step at delta, 1: power law

    def __post_init__(self):
        if self.dim not in (1, 2, 3):
            raise ValueError(f"dim must be 1, 2 or 3, got {self.dim!r}")
        if self.law not in (0, 1):
            raise ValueError(f"law must be 0 (step) or 1 (power), got {self.law!r}")

    @property
    def tag(self) -> str:
        return (f"d{self.dim}_{'walls' if self.walls else 'periodic'}"
                f"_t{int(self.types)}_h{int(self.hopping)}_l{self.law}")


def kernel_dir() -> Path:
    """Folder of generated kernel modules: $GRANULAR_SHOCK_KERNEL_DIR, else a per-user
    cache folder, else the temporary folder."""
    env = os.environ.get("GRANULAR_SHOCK_KERNEL_DIR")
    candidates = [Path(env)] if env else []
    candidates.append(Path.home() / ".cache" / "granular-shock" / "kernels")
    candidates.append(Path(tempfile.gettempdir()) / "granular-shock-kernels")
    for c in candidates:
        try:
            c.mkdir(parents=True, exist_ok=True)
            probe = c / ".write-probe"
            probe.write_text("")
            probe.unlink()
            return c
        except OSError:
            continue
    raise OSError("no writable folder for generated kernels; set GRANULAR_SHOCK_KERNEL_DIR")


def _source(cfg: KernelConfig) -> str:
    text = _TEMPLATE.read_text()
    block = ("# ---- CONFIGURATION (generated) ----\n"
             f"DIM = {cfg.dim}\nWALLS = {cfg.walls}\nTYPES = {cfg.types}\n"
             f"HOPPING = {cfg.hopping}\nLAW = {cfg.law}\n"
             "# ---- END CONFIGURATION ----")
    out, n = _BLOCK.subn(block, text)
    if n != 1:
        raise RuntimeError("kernel template has no configuration block")
    return out


def load_kernels(cfg: KernelConfig):
    """The kernel module for `cfg` (generated, imported and cached on first use)."""
    if cfg in _LOADED:
        return _LOADED[cfg]
    src = _source(cfg)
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
