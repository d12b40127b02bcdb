"""Twelve forgetting Q-learning joint modules re-centre Talos's ZMP after a payload appears.

Talos stands in the analytic plant; from episode 21 on a 10 kg payload sits
5 cm in front of its trunk, unknown to the stabilizer. The modules adjust the
leg-joint offsets of the gait by -1, 0 or +1 degree per decision, in turns;
the fixed gait is shown for comparison.
"""

from __future__ import annotations

from dataclasses import replace

from zmpq.joint_modules.scenarios import Scenario
from zmpq.joint_modules.training import LearningConfig, train


def main() -> None:
    """Train for 40 episodes and print the ZMP distance to the polygon centre."""
    config = LearningConfig("talos", Scenario("payload-shift", change_episode=20), episodes=40)
    # The fixed gait does not learn: one episode without and one with the payload.
    fixed_config = replace(
        config, method="fixed", scenario=Scenario("payload-shift", 1), episodes=2
    )
    fixed = train(fixed_config, seed=0).episodes["mean_gap_m"].to_numpy()
    learned = train(config, seed=0).episodes
    print("episode  environment   fixed gait   forgetting modules   (mean ZMP-centre distance)")
    for episode in range(0, config.episodes, 2):
        changed = config.scenario.changed(episode)
        print(
            f"{episode + 1:7d}  {'payload' if changed else 'no payload':<12}"
            f" {1000 * fixed[int(changed)]:7.1f} mm"
            f"   {1000 * learned['mean_gap_m'][episode]:10.1f} mm"
        )
    offsets = {c[7:-4]: v for c, v in learned.iloc[-1].items() if str(c).startswith("offset_")}
    moved = {name: float(value) for name, value in offsets.items() if value != 0.0}
    print("final offsets (deg):", moved)


if __name__ == "__main__":
    main()
