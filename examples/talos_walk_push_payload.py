"""Talos walks four steps with an unknown 5 kg payload and takes a lateral push.

The walking pattern (footsteps + ZMP preview control) feeds the QP
stabilizer, which drives the analytic Pinocchio plant at 1 kHz. The plant
carries a payload the controller does not know about, and a 0.1 s push hits
the trunk during the second step. The script prints the run summary and
writes the log, the summary and the plots into ``out/talos_walk``.
"""

from __future__ import annotations

from zmpq import Biped
from zmpq.pattern import plan_walk
from zmpq.plants.disturbances import Payload, Push
from zmpq.plots.walk import plot_walk
from zmpq.simulation import format_summary, save_result, simulate


def main() -> None:
    """Plan, simulate with the disturbances, save and report."""
    biped = Biped.load("talos")
    plan = plan_walk(biped, steps=4, step_length=0.2, dt=0.001)
    push = Push(force=60.0, direction="y", start=2.6, duration=0.1)  # 6 N s to the left
    payload = Payload(mass=5.0, offset_in_trunk=(0.05, 0.0, 0.2))  # kg, m
    result = simulate(biped, plan, pushes=[push], payload=payload, progress=False)
    paths = save_result(result, "out/talos_walk")
    plot_walk(result.log, plan, biped.sole_length, biped.sole_width, "out/talos_walk")
    print(format_summary(result.summary))
    print(f"log: {paths['log']}")


if __name__ == "__main__":
    main()
