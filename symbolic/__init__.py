"""Derivations: M (eq. 50) with symbolic images, cameras and plane (`mvrank.symbolic.symbols`).

The named constraint families (bilinear (18), trilinear (19), …) and their exports are not here yet.
"""
