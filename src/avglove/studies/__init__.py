"""Studies: parameter sweeps and multi-objective optimization."""
