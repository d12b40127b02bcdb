"""Benchmark: stabilizer tick time per QP backend and the simulation's real-time factor.

A tick is the controller's work in one control period: model update
(Pinocchio passes and frame quantities), QP build and QP solve. A Talos
walk is simulated once at 1 kHz with the default backend (its real-time
factor is simulated time over the closed loop's time, plant and logging
included); then every backend replays the controller on the logged states.
Times are given both as wall time (``perf_counter``) and as the thread's CPU
time (``thread_time``): on a shared machine the CPU time shows the cost of
the code, the wall time adds the waits for a core. The cyclic garbage
collector is paused during the replay, as in ``simulate``. Targets apply to
the default backend. Every backend replays the walk ``ROUNDS`` times,
interleaved with the others.
"""

from __future__ import annotations

import gc
import os
import time

import numpy as np
import qpsolvers

from zmpq.biped import Biped
from zmpq.pattern import plan_walk
from zmpq.simulation import simulate
from zmpq.stabilizer.qp import build_qp, task_rows
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.solve import solve_qp
from zmpq.stabilizer.stabilizer import Stabilizer
from zmpq.walk_plan import WalkPlan

STEPS = 4
TARGET_MEDIAN_US = 150.0
TARGET_P99_US = 500.0
TARGET_RTF = 3.0
ROUNDS = 2
"""Replays per backend; the statistics are over the ticks of all rounds."""


def replay(
    biped: Biped, plan: WalkPlan, log, settings: StabilizerSettings
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Wall and CPU time of ``Stabilizer.step`` and backend time, in us, per logged state."""
    stabilizer = Stabilizer(biped, settings)
    # rows contiguous, as the plant's state is in the closed loop
    qs = np.ascontiguousarray(log[[f"q_{i}" for i in range(biped.nq)]].to_numpy())
    vs = np.ascontiguousarray(log[[f"v_{i}" for i in range(biped.nv)]].to_numpy())
    stances = [tuple(s.split("+")) if s != "none" else () for s in log["stance"]]
    wall, cpu, backend = np.zeros(len(log)), np.zeros(len(log)), np.zeros(len(log))
    gc.collect()
    gc.disable()  # as in simulate()
    for tick in range(len(log)):
        start_wall, start_cpu = time.perf_counter_ns(), time.thread_time_ns()
        solution = stabilizer.step(qs[tick], vs[tick], plan, tick, stances[tick])
        cpu[tick] = (time.thread_time_ns() - start_cpu) / 1e3
        wall[tick] = (time.perf_counter_ns() - start_wall) / 1e3
        backend[tick] = solution.solve_time * 1e6
    gc.enable()
    return wall, cpu, backend


CANDIDATES = {
    "daqp": StabilizerSettings(solver="daqp"),
    "daqp via qpsolvers": StabilizerSettings(solver="daqp", direct_daqp=False),
} | {
    name: StabilizerSettings(solver=name) for name in qpsolvers.available_solvers if name != "daqp"
}
"""What is replayed: the default (DAQP called directly), DAQP through
qpsolvers' wrapper, and every other installed qpsolvers backend."""


def phases(biped: Biped, plan: WalkPlan, log) -> np.ndarray:
    """Median wall time (us) of the default tick's phases over the logged states.

    Columns: model update, task rows alone (timed in an extra call, as the
    QP build computes them again), QP build (task rows included), solve, and
    the backend call within the solve.
    """
    stabilizer = Stabilizer(biped)
    state, settings = stabilizer.state, stabilizer.settings
    qs = np.ascontiguousarray(log[[f"q_{i}" for i in range(biped.nq)]].to_numpy())
    vs = np.ascontiguousarray(log[[f"v_{i}" for i in range(biped.nv)]].to_numpy())
    stances = [tuple(s.split("+")) if s != "none" else () for s in log["stance"]]
    times = np.zeros((len(log), 5))
    gc.collect()
    gc.disable()
    for tick in range(len(log)):
        start = time.perf_counter_ns()
        state.update(qs[tick], vs[tick], stances[tick])
        updated = time.perf_counter_ns()
        task_rows(state, stabilizer.tasks, plan, tick)
        rows = time.perf_counter_ns()
        problem = build_qp(state, stabilizer.tasks, plan, tick, settings)
        built = time.perf_counter_ns()
        solution = solve_qp(problem, settings.solver)
        solved = time.perf_counter_ns()
        times[tick, :4] = np.diff([start, updated, rows, built, solved]) / 1e3
        times[tick, 4] = solution.solve_time * 1e6
    gc.enable()
    return np.median(times, axis=0)


def verdict(value: float, limit: float, below: bool = True) -> str:
    ok = value <= limit if below else value >= limit
    return "pass" if ok else "FAIL"


def main() -> None:
    """Simulate, replay with every backend and print the tables."""
    biped = Biped.load("talos")
    plan = plan_walk(biped, steps=STEPS, step_length=0.2, dt=0.001)
    default = StabilizerSettings().solver
    result = simulate(biped, plan, progress=False)
    summary = result.summary
    cpu_seconds = summary["cpu_time_s"]
    simulated = summary["duration_s"]
    width = max(len(label) for label in CANDIDATES)
    print(f"Talos {STEPS}-step walk, {len(plan)} ticks at 1 kHz, load {os.getloadavg()[0]:.1f}")
    header = (
        f"{'backend':<{width}} {'wall med':>8} {'wall p99':>8} {'CPU med':>8} {'CPU p99':>8} "
        f"{'QP med':>7}  "
        f"(us per tick)  targets median <= {TARGET_MEDIAN_US:.0f}, p99 <= {TARGET_P99_US:.0f}"
    )
    print(header)
    print("-" * len(header))
    samples: dict[str, list[tuple[np.ndarray, np.ndarray, np.ndarray]]] = {
        label: [] for label in CANDIDATES
    }
    for _ in range(ROUNDS):  # interleaved, so that a slow spell of the machine hits every backend
        for label, settings in CANDIDATES.items():
            samples[label].append(replay(biped, plan, result.log, settings))
    for solver in CANDIDATES:
        wall, cpu, backend = (np.concatenate(parts) for parts in zip(*samples[solver], strict=True))
        row = [
            np.median(wall),
            np.percentile(wall, 99),
            np.median(cpu),
            np.percentile(cpu, 99),
            np.median(backend),
        ]
        text = f"{solver:<{width}} " + " ".join(f"{value:>8.0f}" for value in row[:4])
        text += f" {row[4]:>7.0f}"
        if solver == default:
            text += (
                f"  wall {verdict(row[0], TARGET_MEDIAN_US)}/{verdict(row[1], TARGET_P99_US)}"
                f", CPU {verdict(row[2], TARGET_MEDIAN_US)}/{verdict(row[3], TARGET_P99_US)}"
            )
        print(text)
    update, rows, build, solve, backend = phases(biped, plan, result.log)
    print(
        f"{default} tick by phase, median us: model update {update:.0f}, QP build {build:.0f} "
        f"(task rows {rows:.0f}), solve {solve:.0f} (backend {backend:.0f})"
    )
    print(
        f"{default} tick in the closed loop itself (plant steps in between), us: median "
        f"{summary['tick_time_median_s'] * 1e6:.0f}, p99 {summary['tick_time_p99_s'] * 1e6:.0f}"
    )
    wall_rtf = summary["real_time_factor"]
    cpu_rtf = simulated / cpu_seconds
    print(
        f"real-time factor ({default}, closed loop): wall {wall_rtf:.2f} "
        f"{verdict(wall_rtf, TARGET_RTF, below=False)}, CPU {cpu_rtf:.2f} "
        f"{verdict(cpu_rtf, TARGET_RTF, below=False)} (target >= {TARGET_RTF:.0f})"
    )


if __name__ == "__main__":
    main()
