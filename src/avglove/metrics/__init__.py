"""Metrics: the W_h weighting, transmissibility and the ISO 10819 screening estimate."""
