"""Derivations: minors of M as polynomials (issue 3 builds the named constraint families here)."""
