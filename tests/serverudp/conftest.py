"""The HELIOS-base games need the shared real stack (for HELIOS, not for its server): the real-server
tests' fixture, which fails under CI (`CI=true`) and skips with one line elsewhere."""

from tests.realserver.conftest import real_stack  # noqa: F401  (the fixture)
