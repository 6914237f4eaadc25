"""The base layer: what every package of the toolkit shares and nothing physical.

* :mod:`shockbase.errors`  - the exception types users see (one line each in the CLI);
* :mod:`shockbase.checks`  - argument checks whose messages name the argument and the
  allowed values (one policy for theory, sim and fitting);
* :mod:`shockbase.files`   - atomic writes, output-location checks, no silent overwrite;
* :mod:`shockbase.frozen`  - an immutable, hashable mapping (for frozen configuration);
* :mod:`shockbase.curves`  - the one curve format R(t): CSV + JSON sidecar, read and
  written here for both the simulation's export and the fits;
* :mod:`shockbase.resources` - the bundled scenes and curves (package data);
* :mod:`shockbase.plotstyle` - the one plotting style (DPI, Agg figures, PNG + PDF
  writer, data and guide colours) of fitting's and the paper's figures.

Layers (nothing imports upwards): shockbase < theory < sim | fitting < paper < shock CLI.
"""
from .errors import InputError, OutputError, ShockError

try:
    from importlib.metadata import PackageNotFoundError, version as _version

    __version__ = _version("granular-shock")
except Exception:  # pragma: no cover - a source tree that was never installed
    __version__ = "0+unknown"

VERSION = __version__

__all__ = ["ShockError", "InputError", "OutputError", "VERSION", "__version__"]
