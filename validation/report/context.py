"""What every stage of the report shares: the buffer, the resolution, the figure folder, the
calibration and the lumped landings (simulated once, handed to every study that needs them)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import lumped
from lumped.calibration import Calibration

from validation.resolution import Resolution
from validation.studies.reproduction import Landings


@dataclass(frozen=True, eq=False)
class ReportContext:
    """Inputs of every stage (read only: the stages' results travel as arguments).

    Attributes
    ----------
    buffer : lumped.BufferParameters
    resolution : Resolution
        Meshes, steps and landings of the run (``--quick``: ``Resolution.quick()``).
    figure_dir : Path
        Where the sections write their PNGs (inside the temporary report folder).
    calibration : Calibration or None
    calibration_path : str
        The ``--calibration`` file, or "".
    landings : Landings or None
        The paper's four landings (validation.studies.reproduction.paper_landings).
    """
    buffer: lumped.BufferParameters
    resolution: Resolution
    figure_dir: Path
    calibration: Calibration | None = None
    calibration_path: str = ""
    landings: Landings | None = None

    @property
    def physical(self) -> bool:
        """Whether the buffer is of the physical model (any of its options on): its stages
        take none of the paper's laminar calibration."""
        return not self.buffer.is_paper_model
