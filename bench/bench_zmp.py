"""Benchmark: ZMP and support margin per call, next to the raw Pinocchio calls.

Prints the median time per call over many repeats. Target: ``Biped.zmp`` at
most 10 us per call.
"""

from __future__ import annotations

import platform
import timeit

import numpy as np
import pinocchio as pin

from zmpq.biped import Biped

REPEATS = 20
NUMBER = 2000


def median_us(statement: object) -> float:
    """Median time per call of a zero-argument callable, in us."""
    times = timeit.repeat(statement, repeat=REPEATS, number=NUMBER)  # type: ignore[arg-type]
    return float(np.median(times)) / NUMBER * 1e6


def main() -> None:
    """Run the benchmark and print the table."""
    biped = Biped.load("talos")
    rng = np.random.default_rng(0)
    q = biped.random_configuration(rng)
    v = rng.uniform(-0.5, 0.5, biped.nv)
    a = rng.uniform(-1.0, 1.0, biped.nv)
    polygon = biped.support_polygon(biped.reference_configuration())
    point = np.array([0.01, 0.02])
    model, data = biped.model, biped.model.createData()

    def raw_centroidal() -> None:
        pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)

    def raw_centroidal_and_com() -> None:
        pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
        pin.centerOfMass(model, data, q, False)

    rows = [
        ("pin.computeCentroidalMomentumTimeVariation", median_us(raw_centroidal), None),
        ("  + pin.centerOfMass", median_us(raw_centroidal_and_com), None),
        ("Biped.zmp", median_us(lambda: biped.zmp(q, v, a)), 10.0),
        ("SupportPolygon.margin (inside)", median_us(lambda: polygon.margin(point)), None),
        ("SupportPolygon.margin (outside)", median_us(lambda: polygon.margin([0.5, 0.5])), None),
        ("Biped.support_polygon", median_us(lambda: biped.support_polygon(q)), None),
    ]
    print(
        f"ZMP benchmark on {platform.machine()} {platform.processor() or ''}, python "
        f"{platform.python_version()}, pinocchio {pin.__version__}"
    )
    print(f"{'call':<45} {'median us':>10} {'target us':>10} {'':>5}")
    for name, time_us, target in rows:
        verdict = "" if target is None else ("ok" if time_us <= target else "MISS")
        target_text = "" if target is None else f"{target:.1f}"
        print(f"{name:<45} {time_us:>10.2f} {target_text:>10} {verdict:>5}")


if __name__ == "__main__":
    main()
