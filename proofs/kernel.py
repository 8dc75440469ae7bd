"""The proof kernel: a small set of step kinds, each checked by exact polynomial arithmetic (python-flint).

A proof (`mvrank.proofs.claims.Claim.proof`) is a list of steps; a step is never asserted, always checked:

- `Product`: A·B = C as polynomial matrices (a matrix identity);
- `Inverse`: L·A = P (or A·L = P) with P triangular and the stated diagonal: A has full column (row) rank
  wherever the diagonal entries are nonzero (a hypothesis of the claim; none granted: nonzero constants);
- `BlockRank`: A with rows and columns permuted is [[P, X], [Y, Z]], P invertible (P·Q is the stated diagonal),
  X = 0 or Y = 0, Z the stated matrix: rank A = k + rank Z;
- `Kernel`: M·K = 0 and K of full column rank (an `Inverse` of K): rank M ≤ cols(M) − cols(K);
- `RankAtMost`: every (r+1)×(r+1) minor of M is the zero polynomial: rank M ≤ r at every point;
- `Membership`: h·f = Σ qᵢ gᵢ: f ∈ (g) (h = 1) or f ∈ (g) : h^∞;
- `Witness`: at one exact rational point, the stated ranks, zeros and nonzeros: a generic rank (a nonzero minor
  is a nonzero polynomial), or a counterexample to a claim;
- `BlockLowerBound`: A = [[B, C], [Z, 0]] with C of full column rank (an `Inverse`): rank A ≥ cols(C) + rank Z;
- `Degrees`: multidegrees or factorisations of polynomials (a structural fact);
- `Factorisation`: a structural fact computed when checked; with ``refutes=True`` its holding refutes a claim;
- `Search`: a claim's concrete predicate on seeded exact instances (a counterexample, or none in N trials);
- `Sweep`: `mvrank sweep`'s check over generator kinds (numeric evidence);
- `IdealAnswer`: an ideal comparison computed by Singular for seeded exact cameras (`mvrank ideals`; evidence);
- `Uses`: the status of another claim (resolved after every claim ran);
- `AllViews`: M for m views is the stack of its row groups for m up to the bound, and the stated argument that
  extends the per-view facts to every m.

Polynomials live in a `Ring` (a python-flint `fmpq_mpoly` context with named generators, degrevlex). Every
step that states a polynomial fact can be written as a standalone Macaulay2 or Singular script
(`mvrank.proofs.certificates`) that re-checks it without mvrank.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from itertools import combinations
from typing import Any

import flint

from mvrank.geometry import Camera
from mvrank.linalg import Matrix, Vector, matmul, transpose

# --- rings -------------------------------------------------------------------------------------------------


class Ring:
    """Named polynomial variables over QQ (python-flint `fmpq_mpoly`, degrevlex).

    Names must be identifiers without the letter ``u`` (Macaulay2 writes ``_`` as ``u``, see
    `mvrank.symbolic.export.macaulay2_name`).
    """

    def __init__(self, names: Sequence[str]) -> None:
        if len(set(names)) != len(names):
            raise ValueError("Ring: duplicate variable names")
        self.names = tuple(names)
        self.ctx = flint.fmpq_mpoly_ctx.get(self.names, "degrevlex")
        self._gens = dict(zip(self.names, self.ctx.gens(), strict=True))

    def __call__(self, name: str) -> Any:
        return self._gens[name]

    def const(self, c: Any) -> Any:
        return self.ctx.constant(flint.fmpq(c))

    def vec(self, base: str, n: int = 3) -> Vector:
        return [self._gens[f"{base}_{c}"] for c in range(1, n + 1)]

    def mat(self, base: str) -> Matrix:
        return [[self._gens[f"{base}_{r}{c}"] for c in (1, 2, 3)] for r in (1, 2, 3)]

    def camera(self, view: int) -> Camera:
        """Π_i = [R_i, T_i] with generic (not necessarily orthogonal) entries ``R{i}_{rc}``, ``T{i}_{r}``."""
        return Camera(self.mat(f"R{view}"), self.vec(f"T{view}"))

    def zero(self) -> Any:
        return self.ctx.constant(0)

    def lift(self, M: Sequence[Sequence[Any]]) -> Matrix:
        """Every entry as an element of this ring (integers and rationals become constants)."""
        return [[e if isinstance(e, flint.fmpq_mpoly) else self.const(e) for e in row] for row in M]


def vector_names(base: str, n: int = 3) -> list[str]:
    return [f"{base}_{c}" for c in range(1, n + 1)]


def matrix_names(base: str) -> list[str]:
    return [f"{base}_{r}{c}" for r in (1, 2, 3) for c in (1, 2, 3)]


def camera_names(view: int) -> list[str]:
    return matrix_names(f"R{view}") + vector_names(f"T{view}")


# --- outcomes ----------------------------------------------------------------------------------------------


@dataclass
class Outcome:
    """The result of checking one step: `ok` (the step's fact holds), and for refuting steps (`Witness` with
    ``refutes=True``, `Search`, `Sweep`) whether a counterexample was confirmed."""

    ok: bool
    detail: str
    refutes: bool = False
    data: dict[str, Any] = field(default_factory=dict)


class Step:
    """One checked step. Subclasses set `kind`, `text`, and implement `check`."""

    kind: str
    text: str
    certificate: bool = True  # a symbolic certificate (counts towards `proved`); False for numeric evidence

    def check(self) -> Outcome:  # pragma: no cover - abstract
        raise NotImplementedError

    def facts(self) -> list[tuple[str, Any]]:
        """(name, polynomial matrix) pairs and relations for the certificate writers: see `certificates`."""
        return []


def _granted(diagonal: Sequence[Any], hypothesis: str) -> bool:
    """Every diagonal entry is nonzero under the stated hypothesis: a nonzero polynomial when a hypothesis is
    given (it says where the entry does not vanish), a nonzero constant when none is."""
    if hypothesis:
        return all(d != 0 for d in diagonal)
    return all(d != 0 and (not isinstance(d, flint.fmpq_mpoly) or d.is_constant()) for d in diagonal)


def _is_zero_matrix(M: Matrix) -> bool:
    return all(e == 0 for row in M for e in row)


def _shape(M: Matrix) -> tuple[int, int]:
    return len(M), len(M[0]) if M else 0


def _first_difference(A: Matrix, B: Matrix) -> str:
    if _shape(A) != _shape(B):
        return f"shapes differ: {_shape(A)} vs {_shape(B)}"
    for i, (ra, rb) in enumerate(zip(A, B, strict=True)):
        for j, (a, b) in enumerate(zip(ra, rb, strict=True)):
            if a != b:
                d = str(a - b)
                return f"entry ({i + 1}, {j + 1}) differs by {d[:200]}{'…' if len(d) > 200 else ''}"
    return "equal"


@dataclass
class Product(Step):
    """A·B = C (with B = None: A = C) as matrices of polynomials."""

    text: str
    A: Matrix
    B: Matrix | None
    C: Matrix
    ring: Ring
    kind: str = "product"

    def check(self) -> Outcome:
        lhs = self.ring.lift(self.A if self.B is None else matmul(self.A, self.B))
        C = self.ring.lift(self.C)
        ok = _shape(lhs) == _shape(C) and all(a == b for ra, rb in zip(lhs, C, strict=True)
                                              for a, b in zip(ra, rb, strict=True))
        shape = f"{_shape(self.A)}·{_shape(self.B)}" if self.B is not None else f"{_shape(self.A)}"
        return Outcome(ok, f"{shape} = {_shape(C)}: " + ("identity holds" if ok else _first_difference(lhs, C)))


@dataclass
class Inverse(Step):
    """L·A = P (side "left") or A·L = P (side "right") with P triangular and diagonal `diagonal`.

    Wherever every diagonal entry is nonzero (`nonzero` says when, in words: a hypothesis of the claim), P is
    invertible, so A has full column rank (left) or full row rank (right). With `nonzero` empty no hypothesis is
    granted and every diagonal entry must be a nonzero constant.
    """

    text: str
    A: Matrix
    L: Matrix
    diagonal: Sequence[Any]
    nonzero: str
    ring: Ring
    side: str = "left"
    kind: str = "inverse"

    @property
    def product(self) -> Matrix:
        return self.ring.lift(matmul(self.L, self.A) if self.side == "left" else matmul(self.A, self.L))

    def check(self) -> Outcome:
        P = self.product
        n = len(self.diagonal)
        if _shape(P) != (n, n):
            return Outcome(False, f"product is {_shape(P)}, expected {n}×{n}")
        lower = all(P[i][j] == 0 for i in range(n) for j in range(i + 1, n))
        upper = all(P[i][j] == 0 for i in range(n) for j in range(i))
        diag = all(P[i][i] == self.ring.lift([[self.diagonal[i]]])[0][0] for i in range(n))
        ok = (lower or upper) and diag and _granted(self.diagonal, self.nonzero)
        what = "column" if self.side == "left" else "row"
        product = "L·A" if self.side == "left" else "A·L"
        return Outcome(ok, f"{product} is {'triangular' if lower or upper else 'not triangular'}"
                           f" with {'the stated' if diag else 'a different'} diagonal: full {what} rank {n} where "
                           f"{self.nonzero}")


@dataclass
class BlockRank(Step):
    """rank A = k + rank Z: A[rows][:, cols] = [[P, X], [Y, Z]] with P (k×k) invertible and X = 0 or Y = 0.

    P is invertible because P·Q is diagonal with the entries `diagonal` (nonzero where `nonzero` says);
    with Q = None, P must be the identity. `target`, when given, must equal Z.
    """

    text: str
    A: Matrix
    rows: Sequence[int]
    cols: Sequence[int]
    k: int
    ring: Ring
    Q: Matrix | None = None
    diagonal: Sequence[Any] = ()
    nonzero: str = ""
    target: Matrix | None = None
    kind: str = "block-rank"

    def blocks(self) -> tuple[Matrix, Matrix, Matrix, Matrix]:
        A = self.ring.lift(self.A)
        B = [[A[r][c] for c in self.cols] for r in self.rows]
        k = self.k
        return ([row[:k] for row in B[:k]], [row[k:] for row in B[:k]], [row[:k] for row in B[k:]],
                [row[k:] for row in B[k:]])

    def check(self) -> Outcome:
        A = self.A
        if sorted(self.rows) != list(range(len(A))) or sorted(self.cols) != list(range(len(A[0]))):
            return Outcome(False, "rows/cols are not permutations of A's")
        P, X, Y, Z = self.blocks()
        if self.Q is None:
            inv = all(P[i][j] == (1 if i == j else 0) for i in range(self.k) for j in range(self.k))
        else:
            PQ = self.ring.lift(matmul(P, self.Q))
            want = self.ring.lift([[self.diagonal[i] if i == j else 0 for j in range(self.k)] for i in range(self.k)])
            inv = PQ == want and _granted(self.diagonal, self.nonzero)
        zero = _is_zero_matrix(X) or _is_zero_matrix(Y)
        target = self.target is None or self.ring.lift(self.target) == Z
        ok = inv and zero and target
        parts = [f"P ({self.k}×{self.k}) {'invertible' if inv else 'NOT shown invertible'}"
                 + (f" where {self.nonzero}" if self.Q is not None else " (identity)"),
                 "off-diagonal block zero" if zero else "no off-diagonal block is zero"]
        if self.target is not None:
            parts.append("Z is the stated matrix" if target else "Z differs: " + _first_difference(Z, self.ring.lift(
                self.target)))
        return Outcome(ok, "; ".join(parts) + f": rank A = {self.k} + rank Z")


@dataclass
class Kernel(Step):
    """M·K = 0 with K of full column rank (certified by `inverse`, an `Inverse` of K): rank M ≤ cols(M) − cols(K)."""

    text: str
    M: Matrix
    K: Matrix
    inverse: Inverse
    ring: Ring
    kind: str = "kernel"

    def check(self) -> Outcome:
        MK = self.ring.lift(matmul(self.M, self.K))
        zero = _is_zero_matrix(MK)
        inv = self.inverse.check()
        bound = len(self.M[0]) - len(self.K[0])
        ok = zero and inv.ok and self.inverse.A is self.K
        return Outcome(ok, f"M·K {'= 0' if zero else '≠ 0: ' + _first_difference(MK, [[0] * len(MK[0])] * len(MK))}; "
                           f"K: {inv.detail}: rank M ≤ {bound}", data={"bound": bound})


@dataclass
class RankAtMost(Step):
    """Every (r+1)×(r+1) minor of M is the zero polynomial: rank M ≤ r at every point of the parameters."""

    text: str
    M: Matrix
    r: int
    ring: Ring
    kind: str = "rank-at-most"

    def check(self) -> Outcome:
        from mvrank.symbolic.minors import minors

        M = self.ring.lift(self.M)
        size = self.r + 1
        if size > min(_shape(M)):
            return Outcome(True, f"{_shape(M)} matrix: rank ≤ {min(_shape(M))} ≤ {self.r} trivially")
        labels = [None] * len(M)
        found, zeros, _ = minors(M, size, labels)  # type: ignore[arg-type]
        ok = not found
        detail = (f"all {zeros} minors of size {size} vanish identically: rank ≤ {self.r}" if ok else
                  f"{len(found)} nonzero {size}×{size} minor(s), e.g. rows {list(found[0].rows)} cols "
                  f"{list(found[0].cols)}")
        return Outcome(ok, detail)


@dataclass
class Membership(Step):
    """h·f = Σ qᵢ gᵢ: f lies in the ideal (g) (h = 1) or in its saturation (g) : h^∞ (h a stated multiplier)."""

    text: str
    f: Any
    generators: Sequence[Any]
    quotients: Sequence[Any]
    ring: Ring
    multiplier: Any = 1
    kind: str = "membership"

    def check(self) -> Outcome:
        r = self.ring
        lift = lambda p: p if isinstance(p, flint.fmpq_mpoly) else r.const(p)  # noqa: E731
        rhs = r.zero()
        for q, g in zip(self.quotients, self.generators, strict=True):
            rhs = rhs + lift(q) * lift(g)
        lhs = lift(self.multiplier) * lift(self.f)
        ok = lhs == rhs and lift(self.f) != 0
        h = "" if self.multiplier == 1 else "h·"
        return Outcome(ok, f"{h}f = Σ qᵢgᵢ over {len(self.generators)} generators: "
                           + ("holds" if ok else f"differs by {str(lhs - rhs)[:200]}"))


def evaluate(M: Matrix, ring: Ring, point: dict[str, Any]) -> list[list[flint.fmpq]]:
    """M at an exact point (every variable of `ring` given a rational value)."""
    values = [flint.fmpq(point[n]) for n in ring.names]
    out = []
    for row in M:
        out.append([e(*values) if isinstance(e, flint.fmpq_mpoly) else flint.fmpq(e) for e in row])
    return out


def exact_rank(M: Sequence[Sequence[Any]]) -> int:
    if not M or not M[0]:
        return 0
    return flint.fmpq_mat([[flint.fmpq(e) for e in row] for row in M]).rank()


@dataclass
class Witness(Step):
    """At one exact rational point: each matrix in `ranks` has the stated rank, each polynomial in `zero`
    vanishes and each in `nonzero` does not. With ``refutes=True`` the point is a counterexample to the claim
    (the claim's hypotheses hold there and its conclusion fails)."""

    text: str
    ring: Ring
    point: dict[str, Any]
    ranks: Sequence[tuple[str, Matrix, int]] = ()
    zero: Sequence[tuple[str, Any]] = ()
    nonzero: Sequence[tuple[str, Any]] = ()
    refutes: bool = False
    kind: str = "witness"

    def check(self) -> Outcome:
        missing = [n for n in self.ring.names if n not in self.point]
        if missing:
            return Outcome(False, f"the point gives no value to {', '.join(missing[:5])}")
        parts, ok = [], True
        for name, M, want in self.ranks:
            got = exact_rank(evaluate(M, self.ring, self.point))
            ok &= got == want
            parts.append(f"rank {name} = {got}" + ("" if got == want else f" (expected {want})"))
        for name, p in self.zero:
            v = evaluate([[p]], self.ring, self.point)[0][0]
            ok &= v == 0
            parts.append(f"{name} = {v}")
        for name, p in self.nonzero:
            v = evaluate([[p]], self.ring, self.point)[0][0]
            ok &= v != 0
            parts.append(f"{name} = {v}" + ("" if v != 0 else " (expected ≠ 0)"))
        return Outcome(ok, "; ".join(parts), refutes=self.refutes and ok,
                       data={"point": {k: str(flint.fmpq(v)) for k, v in sorted(self.point.items())}})


@dataclass
class Degrees(Step):
    """A structural fact about polynomials, read off their exponents: `predicate(polys)` → (holds, detail)."""

    text: str
    polys: Sequence[Any]
    predicate: Callable[[Sequence[Any]], tuple[bool, str]]
    kind: str = "degrees"

    def check(self) -> Outcome:
        ok, detail = self.predicate(self.polys)
        return Outcome(ok, detail)


@dataclass
class Search(Step):
    """A claim's concrete predicate on `trials` seeded exact instances: `instance(rng)` → (holds, record).

    Never a proof: it refutes (a counterexample, `refutes=True`) or reports that none was found.
    """

    text: str
    instance: Callable[[random.Random], tuple[bool, dict[str, Any]]]
    trials: int
    seed: int
    kind: str = "search"
    certificate: bool = False

    def check(self) -> Outcome:
        rng = random.Random(f"search:{self.seed}:{self.text}")
        for t in range(self.trials):
            holds, record = self.instance(rng)
            if not holds:
                return Outcome(True, f"counterexample at trial {t + 1} of {self.trials}", refutes=True,
                               data={"counterexample": record, "trial": t + 1})
        return Outcome(True, f"no counterexample in {self.trials} exact instances (seed {self.seed})",
                       data={"trials": self.trials})


@dataclass
class Sweep(Step):
    """`mvrank sweep`'s check (Theorem 1's bounds and the rank each construction guarantees) on `scenes` exact
    scenes of the generator `kinds`, m cycling over each kind's views (`mvrank.numeric.sweep.check_chunk`)."""

    text: str
    kinds: Sequence[str]
    scenes: int
    seed: int
    kind: str = "sweep"
    certificate: bool = False

    def check(self) -> Outcome:
        from mvrank.numeric.sweep import check_chunk

        records = check_chunk(list(self.kinds), self.seed, 0, self.scenes, None, False)
        counts: dict[str, dict[str, int]] = {}
        problems = []
        for r in records:
            c = counts.setdefault(r["kind"], {})
            c[r["verdict"]] = c.get(r["verdict"], 0) + 1
            if "scene" in r:
                problems.append(r)
        counter = [p for p in problems if p["counterexample"]]
        unexpected = [p for p in problems if p["unexpected"]]
        data = {"kinds": {k: counts.get(k, {}) for k in self.kinds}, "scenes": self.scenes, "seed": self.seed,
                "counterexamples": len(counter), "unexpected": len(unexpected)}
        if counter:
            data["counterexample"] = {k: counter[0][k] for k in ("kind", "seed", "m", "params", "rank", "bounds")}
        detail = (f"{self.scenes} exact scenes of {len(self.kinds)} kind(s): {len(counter)} counterexample(s), "
                  f"{len(unexpected)} unexpected")
        return Outcome(not unexpected, detail, refutes=bool(counter), data=data)


@dataclass
class Experiment(Step):
    """A claim about measurements (the paper's simulation): `measure()` runs a seeded experiment and returns
    (holds, detail, data) — whether what the text says is what was measured, the numbers that say so, and the
    record. It decides ``reproduced`` or ``not-reproduced``; it is never a proof and never a counterexample."""

    text: str
    measure: Callable[[], tuple[bool, str, dict[str, Any]]]
    kind: str = "experiment"
    certificate: bool = False

    def check(self) -> Outcome:
        holds, detail, data = self.measure()
        return Outcome(holds, detail, data=data)


@dataclass
class Uses(Step):
    """The conclusion of another claim; checked after every claim ran (its status must be `statuses`)."""

    text: str
    claim: str
    statuses: tuple[str, ...] = ("proved",)
    kind: str = "uses"

    def check(self) -> Outcome:  # resolved by the runner, which knows every claim's status
        raise RuntimeError("Uses steps are resolved by mvrank.proofs.verify")


@dataclass
class AllViews(Step):
    """The extension to every m: `build(m)` → (M, blocks) with M the matrix for m views and `blocks` its row
    groups built one view at a time; checked equal for m = `low` … `high`. The statement `argument` says why
    the per-view facts then hold for every m (it is stated here, not hidden)."""

    text: str
    build: Callable[[int], tuple[Matrix, list[Matrix]]]
    low: int
    high: int
    argument: str
    kind: str = "all-views"

    def check(self) -> Outcome:
        for m in range(self.low, self.high + 1):
            M, blocks = self.build(m)
            stacked = [row for b in blocks for row in b]
            if M != stacked:
                return Outcome(False, f"m = {m}: M is not the stack of its row groups")
        return Outcome(True, f"M is the stack of its per-view row groups for m = {self.low}…{self.high}; "
                             f"{self.argument}")


@dataclass
class BlockLowerBound(Step):
    """rank A ≥ rank C + rank Z: A with rows `top` + `bottom` and columns `left` + `right` is [[B, C], [Z, 0]].

    C (rows `top`, columns `right`) has full column rank by `inverse` (an `Inverse` whose matrix equals C), Z (rows
    `bottom`, columns `left`) must equal `target`. Why the bound holds: take columns of Z that are independent and
    the columns of C; a vanishing combination has, in the bottom rows, a vanishing combination of the chosen
    columns of Z (the bottom-right block is zero), so those coefficients are 0, and then the C part is 0 too.
    """

    text: str
    A: Matrix
    top: Sequence[int]
    bottom: Sequence[int]
    left: Sequence[int]
    right: Sequence[int]
    inverse: Inverse
    target: Matrix
    ring: Ring
    kind: str = "block-lower-bound"

    def check(self) -> Outcome:
        A = self.ring.lift(self.A)
        rows_ok = sorted([*self.top, *self.bottom]) == list(range(len(A)))
        cols_ok = sorted([*self.left, *self.right]) == list(range(len(A[0])))
        if not (rows_ok and cols_ok):
            return Outcome(False, "top/bottom rows or left/right columns do not partition A")
        C = [[A[r][c] for c in self.right] for r in self.top]
        Z = [[A[r][c] for c in self.left] for r in self.bottom]
        zero = all(A[r][c] == 0 for r in self.bottom for c in self.right)
        inv = self.inverse.check()
        same = self.inverse.side == "left" and self.ring.lift(self.inverse.A) == C
        target = self.ring.lift(self.target) == Z
        ok = rows_ok and cols_ok and zero and inv.ok and same and target
        parts = ["bottom-right block zero" if zero else "bottom-right block NOT zero",
                 f"C ({len(C)}×{len(C[0])}): {inv.detail}" if same else "the inverse is not a left inverse of C",
                 "Z is the stated matrix" if target else "Z differs from the stated matrix"]
        return Outcome(ok, "; ".join(parts) + f": rank A ≥ {len(self.right)} + rank Z", data={"bound": len(self.right)})


@dataclass
class Factorisation(Step):
    """A structural fact computed when checked: `run()` → (holds, detail, data). With ``refutes=True`` the fact, when
    it holds, is a counterexample to the claim (the outcome is then ``refutes=True``), as a `Search` that found one."""

    text: str
    run: Callable[[], tuple[bool, str, dict[str, Any]]]
    refutes: bool = False
    kind: str = "factorisation"

    def check(self) -> Outcome:
        holds, detail, data = self.run()
        if self.refutes:
            return Outcome(True, detail, refutes=holds, data=data)
        return Outcome(holds, detail, data=data)


@dataclass
class IdealAnswer(Step):
    """An ideal-theoretic question answered by Singular (`mvrank.symbolic.questions.ask`): `accept(answer)` →
    (holds, detail, data). For one seeded exact camera set it is evidence (``certificate=False``): it supports
    `verified`, or refutes (``refutes=True``: its holding is a counterexample). With ``cameras="symbolic"`` the
    computation is over QQ(R, T) and holds for generic cameras: then it may be a proof step (``certificate=True``).
    Without Singular the step does not hold and says why (the claim stays `open`); it never guesses."""

    text: str
    question: str
    views: int
    accept: Callable[[Any], tuple[bool, str, dict[str, Any]]]
    cameras: str = "generic"
    seed: int = 0
    refutes: bool = False
    kind: str = "ideal"
    certificate: bool = False
    role: str = ""  # the comparison `accept` reads (set by `verdict_is` users): exported as a Macaulay2 script

    def check(self) -> Outcome:
        from mvrank.symbolic.questions import ask_once
        from mvrank.symbolic.singular import find_singular

        path, how = find_singular()
        if path is None:
            return Outcome(False, f"not computed: {how}", data={"not_computed": how})
        answer = ask_once(self.question, self.views, self.cameras, self.seed)
        holds, detail, data = self.accept(answer)
        data = {"question": self.question, "views": self.views, "cameras": self.cameras, "seed": self.seed, **data}
        detail = f"{self.question} (m = {self.views}, {self.cameras} cameras, seed {self.seed}): {detail}"
        if self.refutes:
            return Outcome(True, detail, refutes=holds, data=data)
        return Outcome(holds, detail, data=data)


def verdict_is(role: str, *accepted: str) -> Callable[[Any], tuple[bool, str, dict[str, Any]]]:
    """An `IdealAnswer.accept` that holds when comparison `role`'s verdict starts with one of `accepted`."""

    def accept(answer: Any) -> tuple[bool, str, dict[str, Any]]:
        c = answer.comparison(role)
        verdict = c.verdict
        return (any(verdict.startswith(a) for a in accepted), f"{role}: {verdict}",
                {"comparison": {"role": role, **c.as_json()}})

    return accept


# --- helpers used by the statement modules -------------------------------------------------------------------


def block_diag(blocks: Sequence[Matrix], zero: Any) -> Matrix:
    rows = sum(len(b) for b in blocks)
    cols = sum(len(b[0]) for b in blocks)
    out = [[zero] * cols for _ in range(rows)]
    r0 = c0 = 0
    for b in blocks:
        for i, row in enumerate(b):
            for j, e in enumerate(row):
                out[r0 + i][c0 + j] = e
        r0 += len(b)
        c0 += len(b[0])
    return out


def column(v: Vector) -> Matrix:
    return [[e] for e in v]


def nonzero_minor(M: Matrix, ring: Ring, point: dict[str, Any], size: int) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """Rows and columns of a size×size minor of M that is nonzero at `point` (raises if there is none)."""
    E = evaluate(M, ring, point)
    for rows in combinations(range(len(E)), size):
        for cols in combinations(range(len(E[0])), size):
            if exact_rank([[E[r][c] for c in cols] for r in rows]) == size:
                return rows, cols
    raise ValueError(f"no nonzero {size}×{size} minor at the point")


__all__ = [
    "AllViews",
    "BlockLowerBound",
    "BlockRank",
    "Degrees",
    "Factorisation",
    "Inverse",
    "Kernel",
    "Membership",
    "Outcome",
    "Product",
    "RankAtMost",
    "Ring",
    "Search",
    "Step",
    "Sweep",
    "Uses",
    "Witness",
    "block_diag",
    "camera_names",
    "column",
    "evaluate",
    "exact_rank",
    "matrix_names",
    "nonzero_minor",
    "transpose",
    "vector_names",
]
