"""Test configuration: property-based tests draw the same examples on every run, so a
green suite stays green on CI; set HYPOTHESIS_PROFILE=explore to draw new ones."""
import os

from hypothesis import settings

settings.register_profile("default", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))
