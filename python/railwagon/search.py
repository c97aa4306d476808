"""Safe speed by bisection, as a generator that the study drives.

`safe_speed_search(lo, hi, tol, checks)` yields the speeds it wants a verdict for and is sent
back True (unsafe) or False (safe). Order of probes:

1. `hi`: safe there means the safe speed is at least `hi` (censored above, no bisection).
2. bisection of [lo, hi] until hi - lo <= tol, `lo` assumed safe until tested;
3. if no probe was safe, `lo` itself: unsafe there means the safe speed is below `lo`;
4. the monotonicity check: `checks` speeds below the limit found (limit - k tol, k = 1..checks,
   not below `lo`); any of them unsafe makes the case non-monotone, reported, not hidden.

The search is a pure function of the verdicts, so the same seed gives the same probes and the
same result with any number of workers. `bisect` drives it with a plain function (tests).
"""

from dataclasses import dataclass, field


@dataclass
class SearchResult:
    safe: float  # highest speed found safe, m/s (lo when censored below)
    unsafe: float | None  # lowest unsafe speed of the final bracket, None when safe at hi
    censored: str  # "", "above" (safe at hi), "below" (unsafe at lo)
    nonmonotone: list = field(default_factory=list)  # speeds below `safe` found unsafe
    probes: list = field(default_factory=list)  # (speed, unsafe) in probe order
    # From every stored run of the cell (the study's `evaluate`): the lowest speed that trips,
    # None when none does, and the conservative limit: the highest tested speed with no trip at
    # or below it, at most `safe` (None when the lowest tested speed trips). Where the verdict is
    # monotone that is `safe`; where it is not, it is lower.
    first_trip: float | None = None
    tested_safe: float | None = None


def safe_speed_search(lo=5.0, hi=150.0, tol=1.0, checks=2):
    """Generator: yields speeds, receives verdicts (True = unsafe), returns a SearchResult."""
    if not (0 < lo < hi) or tol <= 0:
        raise ValueError(f"need 0 < lo < hi and tol > 0, got lo={lo}, hi={hi}, tol={tol}")
    probes = []

    def probe(v):
        verdict = yield v
        probes.append((v, bool(verdict)))
        return bool(verdict)

    if not (yield from probe(hi)):
        return SearchResult(safe=hi, unsafe=None, censored="above", probes=probes)
    a, b = lo, hi
    a_tested = False
    while b - a > tol:
        mid = 0.5 * (a + b)
        if (yield from probe(mid)):
            b = mid
        else:
            a, a_tested = mid, True
    if not a_tested:
        if a != lo:  # cannot happen: a only moves when a probe is safe
            raise AssertionError("bisection lost its lower bound")
        if (yield from probe(lo)):
            return SearchResult(safe=lo, unsafe=lo, censored="below", probes=probes)
    bad = []
    for k in range(1, checks + 1):
        v = a - k * tol
        if v < lo - 1e-9:
            break
        if (yield from probe(v)):
            bad.append(v)
    return SearchResult(safe=a, unsafe=b, censored="", nonmonotone=bad, probes=probes)


def bisect(verdict, lo=5.0, hi=150.0, tol=1.0, checks=2):
    """Runs the search with a plain function `verdict(speed) -> True when unsafe`."""
    gen = safe_speed_search(lo, hi, tol, checks)
    try:
        v = next(gen)
        while True:
            v = gen.send(verdict(v))
    except StopIteration as stop:
        return stop.value
