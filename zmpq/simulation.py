"""The closed loop: walk plan -> stabilizer -> plant, logged tick by tick."""

from __future__ import annotations

import gc
import json
import math
import os
import sys
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from tqdm import tqdm

from zmpq.biped import Biped
from zmpq.plants.disturbances import Payload, Push
from zmpq.plants.pinocchio_plant import PinocchioPlant
from zmpq.plants.plant import Plant
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.solve import StabilizerSolution
from zmpq.stabilizer.stabilizer import Stabilizer
from zmpq.support import SupportPolygon
from zmpq.walk_plan import WalkPlan

LOG_NAME = "log.csv"
SUMMARY_NAME = "summary.json"


@dataclass(frozen=True)
class SimulationResult:
    """What a closed-loop run produced.

    Attributes:
        log: One row per simulated tick (see :func:`simulate` for the columns).
        summary: Scalars of the run (see :func:`simulate`).
    """

    log: pd.DataFrame
    summary: dict[str, Any]


def simulate(
    biped: Biped,
    plan: WalkPlan,
    settings: StabilizerSettings | None = None,
    pushes: Sequence[Push] = (),
    payload: Payload | None = None,
    plant: Plant | None = None,
    progress: bool | None = None,
) -> SimulationResult:
    """Run the stabilizer on a plant along ``plan`` until its end or a fall.

    Each tick: the plant is told the planned contacts, the stabilizer reads the
    measured state and the soles in contact and returns torques, the plant
    advances by ``plan.dt``. Python's cyclic garbage collector is paused
    during the loop (it caused most tick-time outliers). The loop records
    raw quantities only; the support margins are computed from them once it
    ends, and ``real_time_factor`` is simulated time over the loop's wall
    time.

    Log columns: ``time_s``, ``q_0..q_18``, ``v_0..v_17``, ``com_{x,y,z}_m``
    (controller's model), ``zmp_{planned,commanded,measured}_{x,y}_m``,
    ``margin_{commanded,measured}_m`` (signed distance to the polygon of the
    soles in contact), ``support_{x,y}_{min,max}_m`` (polygon extent),
    ``contact`` (planned phase), ``stance`` (soles in contact),
    ``tau_<joint>_Nm``, ``qp_found``, ``qp_status``,
    ``qp_solve_time_s`` (backend), ``tick_time_s`` (model update + QP build +
    solve).

    Summary keys: robot, solver, direct_daqp, ticks, duration_s, distance_walked_m, fell,
    fall_reason, fall_time_s, min_margin_commanded_m, min_margin_measured_m,
    qp_time_median_s, qp_time_p99_s, tick_time_median_s, tick_time_p99_s,
    qp_failures, wall_time_s, cpu_time_s (process CPU time of the loop),
    real_time_factor.

    Args:
        biped: Robot (its model is the controller's model).
        plan: Walk to track; its ``dt`` is the control and simulation period.
        settings: Stabilizer settings.
        pushes: Pushes on the trunk (ignored if ``plant`` is given).
        payload: Mass on the trunk, unknown to the controller (ignored if
            ``plant`` is given).
        plant: Plant to drive (default: a :class:`PinocchioPlant`).
        progress: Show a tqdm bar (default: when stderr is a terminal).
    """
    stabilizer = Stabilizer(biped, settings)
    if plant is None:
        plant = PinocchioPlant(biped, pushes=pushes, payload=payload)
    recorder = _Recorder(biped, len(plan))
    show = sys.stderr.isatty() if progress is None else progress
    with _collector_paused():
        start, start_cpu = time.perf_counter(), time.process_time()
        for tick in tqdm(range(len(plan)), disable=not show, desc="walk", unit="tick"):
            planned = plan.support_sides(tick)
            plant.set_planned_contacts(planned)
            stance = stance_soles(planned, plant.contacts)
            before = time.perf_counter()
            solution = stabilizer.step(plant.q, plant.v, plan, tick, stance)
            tick_time = time.perf_counter() - before
            recorder.before_step(tick, plan, plant, stabilizer, solution, tick_time)
            plant.step(solution.tau, plan.dt)
            recorder.after_step(tick, plant, stance)
            if plant.fall() is not None:
                break
        # the loop alone, not the collections around it
        wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
    log = recorder.dataframe(plan)
    return SimulationResult(log, _summary(biped, stabilizer, plant, log, (wall, cpu)))


@contextmanager
def _collector_paused() -> Iterator[None]:
    """Pause Python's cyclic garbage collector (its pauses were most tick p99 spikes).

    The loop's objects are freed by reference counting; cycles, if any, are
    collected when the loop ends.
    """
    was_enabled = gc.isenabled()
    gc.collect()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()
        gc.collect()


class _Recorder:
    """Preallocated per-tick arrays, turned into a DataFrame at the end."""

    def __init__(self, biped: Biped, ticks: int) -> None:
        self.biped = biped
        self.ticks = 0
        self.q = np.zeros((ticks, biped.nq))
        self.v = np.zeros((ticks, biped.nv))
        self.com = np.zeros((ticks, 3))
        self.zmp_commanded = np.zeros((ticks, 2))
        self.zmp_measured = np.zeros((ticks, 2))
        self.margins = np.full((ticks, 2), np.nan)
        self.polygons: list[SupportPolygon] = []
        self.polygon_index = np.full(ticks, -1)
        self.extent = np.full((ticks, 4), np.nan)
        self.tau = np.zeros((ticks, 12))
        self.found = np.zeros(ticks, dtype=bool)
        self.status = np.empty(ticks, dtype=object)
        self.stance = np.empty(ticks, dtype=object)
        self.times = np.zeros((ticks, 2))
        self._polygon_key: tuple[str, ...] = ()
        self._polygon: SupportPolygon | None = None
        self._extent = np.full(4, np.nan)

    def before_step(
        self,
        tick: int,
        plan: WalkPlan,
        plant: Plant,
        stabilizer: Stabilizer,
        solution: StabilizerSolution,
        tick_time: float,
    ) -> None:
        self.q[tick], self.v[tick] = plant.q, plant.v
        self.com[tick] = stabilizer.state.com_in_world
        self.zmp_commanded[tick] = stabilizer.commanded_zmp(solution)
        self.tau[tick] = solution.tau
        self.found[tick] = solution.found
        self.status[tick] = solution.status
        self.times[tick] = solution.solve_time, tick_time

    def after_step(self, tick: int, plant: Plant, stance: tuple[str, ...]) -> None:
        self.ticks = tick + 1
        self.stance[tick] = "+".join(stance) if stance else "none"
        self.zmp_measured[tick] = plant.measured_zmp()
        touching = plant.contacts
        polygon = self._support_polygon(plant, tuple(s for s in stance if s in touching))
        if polygon is not None:
            self.extent[tick] = self._extent
        self.polygon_index[tick] = len(self.polygons) - 1 if polygon is not None else -1

    def _margins(self) -> None:
        """Signed margins of both ZMPs to each tick's polygon, after the loop (not real time)."""
        n = self.ticks
        for index, polygon in enumerate(self.polygons):
            ticks = np.flatnonzero(self.polygon_index[:n] == index)
            for column, zmp in enumerate((self.zmp_commanded, self.zmp_measured)):
                usable = ticks[np.isfinite(zmp[ticks]).all(axis=1)]
                self.margins[usable, column] = polygon.margins(zmp[usable])

    def _support_polygon(self, plant: Plant, stance: tuple[str, ...]) -> SupportPolygon | None:
        if not stance:
            self._polygon_key = ()
            return None
        if stance != self._polygon_key:  # soles do not move while in contact
            self._polygon_key = stance
            anchors = getattr(plant, "anchors", None)
            placements = anchors if anchors is not None else self.biped.foot_placements(plant.q)
            self._polygon = SupportPolygon.from_soles(
                [placements[side] for side in stance],
                self.biped.sole_length,
                self.biped.sole_width,
            )
            self.polygons.append(self._polygon)
            vertices = self._polygon.vertices
            self._extent = np.concatenate([vertices.min(axis=0), vertices.max(axis=0)])
        return self._polygon

    def dataframe(self, plan: WalkPlan) -> pd.DataFrame:
        n = self.ticks
        self._margins()
        columns: dict[str, Any] = {"time_s": plan.time[:n]}
        columns.update({f"q_{i}": self.q[:n, i] for i in range(self.q.shape[1])})
        columns.update({f"v_{i}": self.v[:n, i] for i in range(self.v.shape[1])})
        columns.update({f"com_{a}_m": self.com[:n, i] for i, a in enumerate("xyz")})
        for name, array in (
            ("planned", plan.zmp_planned[:n]),
            ("commanded", self.zmp_commanded[:n]),
            ("measured", self.zmp_measured[:n]),
        ):
            columns.update({f"zmp_{name}_{a}_m": array[:, i] for i, a in enumerate("xy")})
        columns["margin_commanded_m"] = self.margins[:n, 0]
        columns["margin_measured_m"] = self.margins[:n, 1]
        for i, name in enumerate(("x_min", "y_min", "x_max", "y_max")):
            columns[f"support_{name}_m"] = self.extent[:n, i]
        columns["contact"] = plan.contact[:n]
        columns["stance"] = self.stance[:n]
        names = _torque_names(self.biped)
        columns.update({f"tau_{name}_Nm": self.tau[:n, i] for i, name in enumerate(names)})
        columns["qp_found"] = self.found[:n]
        columns["qp_status"] = self.status[:n]
        columns["qp_solve_time_s"] = self.times[:n, 0]
        columns["tick_time_s"] = self.times[:n, 1]
        return pd.DataFrame(columns)


def stance_soles(planned: tuple[str, ...], sensed: tuple[str, ...]) -> tuple[str, ...]:
    """Soles the controller treats as stance: planned and sensed in contact.

    A sole the plan lifts off is a swing foot even while it still touches
    the ground (it must be driven up, not held); a sole the plan puts down is
    a stance foot only once its force sensor sees the ground (until then it
    follows its swing trajectory down). If no planned sole is sensed, the
    planned ones are used. The controller thus needs only the plan and
    force sensing, as a real robot has.
    """
    both = tuple(side for side in planned if side in sensed)
    return both if both else planned


def _torque_names(biped: Biped) -> list[str]:
    """Joint names in velocity order (the order of ``tau``)."""
    by_index = dict(zip(biped.joint_v_indices, biped.joint_names, strict=True))
    return [by_index[index] for index in sorted(by_index)]


def _summary(
    biped: Biped,
    stabilizer: Stabilizer,
    plant: Plant,
    log: pd.DataFrame,
    times: tuple[float, float],
) -> dict[str, Any]:
    fall = plant.fall()
    wall, cpu = times
    duration = float(len(log)) * float(log["time_s"].diff().median() if len(log) > 1 else 0.0)
    com = log[["com_x_m", "com_y_m"]].to_numpy()
    qp_times = log["qp_solve_time_s"].to_numpy()
    tick_times = log["tick_time_s"].to_numpy()
    return {
        "robot": biped.name,
        "solver": stabilizer.settings.solver,
        "direct_daqp": stabilizer.settings.direct_daqp,
        "ticks": len(log),
        "duration_s": duration,
        "distance_walked_m": float(np.linalg.norm(com[-1] - com[0])),
        "fell": fall is not None,
        "fall_reason": fall.reason if fall else None,
        "fall_time_s": fall.time if fall else None,
        "min_margin_commanded_m": _nanmin(log["margin_commanded_m"].to_numpy()),
        "min_margin_measured_m": _nanmin(log["margin_measured_m"].to_numpy()),
        "qp_time_median_s": float(np.median(qp_times)),
        "qp_time_p99_s": float(np.percentile(qp_times, 99)),
        "tick_time_median_s": float(np.median(tick_times)),
        "tick_time_p99_s": float(np.percentile(tick_times, 99)),
        "qp_failures": stabilizer.failures,
        "wall_time_s": wall,
        "cpu_time_s": cpu,
        "real_time_factor": duration / wall if wall > 0 else math.inf,
    }


def _nanmin(values: NDArray) -> float | None:
    finite = values[np.isfinite(values)]
    return float(finite.min()) if len(finite) else None


def save_result(result: SimulationResult, out_dir: str | Path) -> dict[str, Path]:
    """Write the log (CSV) and the summary (JSON) into ``out_dir``.

    Each file is written under a temporary name and renamed, so an
    interrupted run never leaves a half-written file.

    Returns:
        Paths keyed ``"log"`` and ``"summary"``.
    """
    directory = Path(out_dir)
    directory.mkdir(parents=True, exist_ok=True)
    paths = {"log": directory / LOG_NAME, "summary": directory / SUMMARY_NAME}
    _atomic_write(paths["log"], lambda tmp: result.log.to_csv(tmp, index=False))
    text = json.dumps(result.summary, indent=2)
    _atomic_write(paths["summary"], lambda tmp: tmp.write_text(text + "\n"))
    return paths


def _atomic_write(path: Path, write: Any) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    write(tmp)
    os.replace(tmp, path)


def format_summary(summary: dict[str, Any]) -> str:
    """Human-readable lines of a run summary (distances in m, times in us)."""
    fell = (
        f"FELL at {summary['fall_time_s']:.3f} s: {summary['fall_reason']}"
        if summary["fell"]
        else "did not fall"
    )
    margin = summary["min_margin_measured_m"]
    return "\n".join(
        [
            f"robot {summary['robot']}, {summary['ticks']} ticks "
            f"({summary['duration_s']:.2f} s simulated), QP backend {summary['solver']}",
            f"distance walked      {summary['distance_walked_m']:.3f} m",
            f"outcome              {fell}",
            "min measured margin  " + (f"{margin * 1000:.1f} mm" if margin is not None else "n/a"),
            f"QP time median/p99   {summary['qp_time_median_s'] * 1e6:.0f} / "
            f"{summary['qp_time_p99_s'] * 1e6:.0f} us",
            f"tick time median/p99 {summary['tick_time_median_s'] * 1e6:.0f} / "
            f"{summary['tick_time_p99_s'] * 1e6:.0f} us",
            f"QP failures          {summary['qp_failures']}",
            f"real-time factor     {summary['real_time_factor']:.2f}",
        ]
    )
