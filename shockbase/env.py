"""The toolkit's environment variables: one prefix, ``SHOCK_``.

* ``SHOCK_KERNEL_DIR`` - the folder of generated kernel modules (sim.core.build);
* ``SHOCK_DATA_DIR`` - a folder that replaces the bundled data (shockbase.resources).

Names of granular-shock 0.1 (``GRANULAR_SHOCK_KERNEL_DIR``) are still read, with a
DeprecationWarning, when the new name is not set.
"""
from __future__ import annotations

import os
import warnings

PREFIX = "SHOCK_"
DEPRECATED_PREFIX = "GRANULAR_SHOCK_"


def getenv(name: str, default=None):
    """The value of the environment variable SHOCK_<name> (e.g. ``getenv("KERNEL_DIR")``),
    else of the 0.1 name GRANULAR_SHOCK_<name> (with a DeprecationWarning that names the
    new one), else `default`. An empty value counts as unset."""
    value = os.environ.get(PREFIX + name)
    if value:
        return value
    old = os.environ.get(DEPRECATED_PREFIX + name)
    if old:
        warnings.warn(f"the environment variable {DEPRECATED_PREFIX}{name} is deprecated; "
                      f"set {PREFIX}{name} instead", DeprecationWarning, stacklevel=2)
        return old
    return default
