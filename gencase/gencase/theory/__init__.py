"""Wave-current theory of the flume (paper Section 3.2, Eqs. 14-30): pure, typed functions shared by
gencase (inlet series, initial condition) and postproc (theoretical reference).

Entry point: build_field(wave, current, depth, g) -> WaveField with eta(x, t), u(x, z, t), w(x, z, t)
and current_u(z), theory frame (z from -d at the bed to 0 at the still surface)."""
from .currents import CurrentProfile, CurrentProfileError, load_current_table
from .dispersion import BlockingError, CriticalLayerError, DispersionError
from .kinematics import WaveField, build_field
from .spec import CurrentSpec, WaveSpec
from .spectra import SpectrumError
from .waves import WaveComponents, WaveSpecError

__all__ = [
    "BlockingError", "CriticalLayerError", "CurrentProfile", "CurrentProfileError", "CurrentSpec",
    "DispersionError", "SpectrumError", "WaveComponents", "WaveField", "WaveSpec", "WaveSpecError",
    "build_field", "load_current_table",
]
