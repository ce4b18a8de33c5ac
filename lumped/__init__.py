"""lumped: the buffer's landing dynamics (two bodies, Hagen-Poiseuille passages, polytropic gas).

>>> import lumped
>>> buffer = lumped.load_buffer()                    # data/buffer.toml
>>> result = lumped.simulate(buffer, v0=3.0)
>>> result.metrics.stroke_max_m, result.history.columns

``import lumped`` stays cheap: the integration (scipy.integrate, pandas) is imported on the
first use of ``simulate``, ``simulate_many``, ``LandingResult`` or ``METHODS`` (a module ``__getattr__``, PEP 562).
"""
import importlib

from lumped.calibration import Calibration
from lumped.errors import GeometryError, IntegrationError, LumpedError, ParameterError
from lumped.parameters import DEFAULT_BUFFER_PATH, BufferParameters, load_buffer

_FROM_INTEGRATION = ("METHODS", "LandingResult", "simulate")
_FROM_BATCH = ("simulate_many",)

__all__ = ["BufferParameters", "Calibration", "DEFAULT_BUFFER_PATH", "GeometryError",
           "IntegrationError", "LandingResult", "LumpedError", "METHODS", "ParameterError",
           "load_buffer", "simulate", "simulate_many"]


def __getattr__(name: str):
    """``simulate``, ``LandingResult``, ``METHODS`` (lumped.integration) and ``simulate_many``
    (lumped.batch), on first use."""
    if name in _FROM_INTEGRATION:
        module = "lumped.integration"
    elif name in _FROM_BATCH:
        module = "lumped.batch"
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
