"""Generic analysis over any registered system (reads its SystemSpec): metrics, comparison
reports, mode-count convergence, calibration, figures, and :func:`simulate` (the engine run
plus the spec's automatic mode-count choice)."""
