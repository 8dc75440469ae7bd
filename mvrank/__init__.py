"""mvrank: the rank conditions on the multiple-view matrix (Ma, Huang, Vidal, Košecká, Sastry, IJCV 2004).

Main results of the hub:
- `multiple_view_matrix` — M of eq. (50), with the plane row (53), over any scalars; the named instances
  `m_p` (16), `m_l` (23), `m_lp` (33), `m_pl` (39), `m_coplanar` (49), `m_eq55`, `m_eq59`, `m_eq60`, and `n_p` (11),
  `n_l` (13);
- `theorem_case` — Theorem 1's case (51) or (52) from the feature pattern alone;
- `load_scene` — a scene file (format ``mvrank-scene/1``) checked against its JSON Schema.
Rooms: `mvrank.numeric` (rank verdicts), `mvrank.symbolic` (derivations), `mvrank.proofs` (certificates).
"""

from mvrank.errors import InputError, MvrankError
from mvrank.geometry import Camera, cayley_rotation, hat, normalize_cameras, unhat
from mvrank.matrix import (
    Feature,
    Pattern,
    line,
    m_coplanar,
    m_eq55,
    m_eq59,
    m_eq60,
    m_l,
    m_lp,
    m_p,
    m_pl,
    multiple_view_matrix,
    n_l,
    n_p,
    pattern_of,
    point,
)
from mvrank.scene import Scene, load_scene
from mvrank.theorem import instance_name, theorem_case

__version__ = "0.1.0"

__all__ = [
    "Camera", "Feature", "InputError", "MvrankError", "Pattern", "Scene", "__version__", "cayley_rotation", "hat",
    "instance_name", "line", "load_scene", "m_coplanar", "m_eq55", "m_eq59", "m_eq60", "m_l", "m_lp", "m_p", "m_pl",
    "multiple_view_matrix", "n_l", "n_p", "normalize_cameras", "pattern_of", "point", "theorem_case", "unhat",
]
