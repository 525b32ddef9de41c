"""gencase: case generator of the wave-current flume (case XML -> case directory for the engine)."""

__version__ = "0.1.0"
