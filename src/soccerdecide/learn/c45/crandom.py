"""The C library's `srandom`/`random` (glibc's TYPE_3 additive generator), as Release 8 draws with them.

R8 defines `Random` as `(random() & 2147483647) / 2147483648.0`: c4.5's windowing draws its
initial windows with it (seeded by `srandom`), c4.5rules' rule-subset search (more than 10 rules
of a class) with the unseeded sequence (glibc behaves as if `srandom(1)`). Written by hand
because the outputs must be the C library's, bit for bit, to reproduce R8's reference runs; the
generator is glibc's documented one: r[i] = r[i-3] + r[i-31] (mod 2^32), output r[i] >> 1,
after seeding r[0..30] with the 16807 linear congruential generator and discarding 310 outputs.
"""

from __future__ import annotations


class CRandom:
    """glibc `random()` state; `random()` returns the next value in 0..2^31-1."""

    def __init__(self, seed: int = 1) -> None:
        self.srandom(seed)

    def srandom(self, seed: int) -> None:
        seed &= 0xFFFFFFFF
        if seed == 0:
            seed = 1  # glibc: a seed of 0 is treated as 1
        r = [0] * 34
        r[0] = seed if seed < 2**31 else seed - 2**32  # int32_t in glibc
        for i in range(1, 31):
            hi, lo = divmod(r[i - 1], 127773) if r[i - 1] >= 0 else (-((-r[i - 1]) // 127773),
                                                                      -((-r[i - 1]) % 127773))
            word = 16807 * lo - 2836 * hi
            if word < 0:
                word += 2147483647
            r[i] = word
        for i in range(31, 34):
            r[i] = r[i - 31]
        self._r = [v & 0xFFFFFFFF for v in r]
        for _ in range(310):
            self._next()

    def _next(self) -> int:
        r = self._r
        v = (r[-31] + r[-3]) & 0xFFFFFFFF
        r.append(v)
        if len(r) > 64:
            del r[:len(r) - 34]
        return v >> 1

    def random(self) -> int:
        return self._next()

    def uniform(self) -> float:
        """R8's `Random` macro: a double in [0, 1)."""
        return (self.random() & 2147483647) / 2147483648.0
