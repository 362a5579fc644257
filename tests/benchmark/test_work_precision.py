#!/usr/bin/python3
"""Self-checks of work_precision.py's Richardson extrapolation against exact power laws.

Run: /usr/bin/python3 tests/benchmark/test_work_precision.py   (exits non-zero on a failure)
"""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import work_precision  # noqa: E402

SIZES = [1.5e-3, 1e-3, 7.5e-4, 5e-4, 3.5e-4]  # the work-precision study's, unequal ratios


def group(depth_of_h):
    return [{"h": h, "depth": depth_of_h(h), "wall": 1.0, "elements": 1, "end": ""} for h in SIZES]


class Extrapolation(unittest.TestCase):
    def test_recovers_an_exact_power_law(self):
        # d = d0 + C h^p is what the fit assumes, so d0 and p come back to the bisection's
        # resolution (1e-10 relative is far below it; 1e-6 leaves room for rounding).
        for p in (0.7, 1.0, 2.0):
            d0, order, _ = work_precision.extrapolate(group(lambda h: 5e-3 - 40.0 * h ** p * 1e-3 ** (1 - p)))
            self.assertAlmostEqual(order, p, delta=1e-6)
            self.assertAlmostEqual(d0, 5e-3, delta=5e-3 * 1e-6)

    def test_refuses_outside_the_asymptotic_range(self):
        # Depth growing with -log h (p -> 0) has no finite limit, nor has p = 0.3 in reach of
        # these sizes (d0 would lie 3x the last step beyond the finest run): no extrapolation.
        d0, order, why = work_precision.extrapolate(group(lambda h: 2e-3 - 3e-4 * math.log(h / 1e-3)))
        self.assertIsNone(d0)
        self.assertIsNone(order)
        self.assertIn("below 0.01", why)
        d0, order, _ = work_precision.extrapolate(group(lambda h: 5e-3 - 1e-3 * (h / 1e-3) ** 0.3))
        self.assertIsNone(d0)
        self.assertAlmostEqual(order, 0.3, delta=1e-6)

    def test_names_growing_and_oscillating_changes(self):
        growing = group(lambda h: 3e-3 + 1e-9 / h)  # p = -1: each refinement moves it more
        self.assertIn("grows", work_precision.extrapolate(growing)[2])
        wobbling = group(lambda h: 3e-3 + (1e-4 if h == 5e-4 else 0.0))
        self.assertEqual(work_precision.extrapolate(wobbling)[2], "the depth oscillates")


if __name__ == "__main__":
    unittest.main()
