"""postproc: reader of flume snapshots, VTK export and numerical gauges."""

from .snapshot import (Counts, Snapshot, SnapshotError, list_snapshots, read_snapshot,
                       write_snapshot)
from .runconf import EosParams, KernelParams, RunConf, RunConfError, read_run_conf

__all__ = ["Counts", "Snapshot", "SnapshotError", "list_snapshots", "read_snapshot",
           "write_snapshot", "EosParams", "KernelParams", "RunConf", "RunConfError",
           "read_run_conf"]
__version__ = "0.1.0"
