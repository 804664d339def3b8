"""Headless figures (matplotlib Agg): UV maps, masks, posed hands coloured by pressure."""

import matplotlib

matplotlib.use("Agg")
