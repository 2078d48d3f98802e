"""Solvers: the harmonic steady state and time integration."""
