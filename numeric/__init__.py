"""Numeric rank verdicts."""
