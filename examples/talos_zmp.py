"""Load Talos, compute its ZMP in three situations and the support margins."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from zmpq import Biped, cart_table_zmp


def main() -> None:
    """Run the tutorial and print what it finds."""
    biped = Biped.load("talos")
    q = biped.reference_configuration()
    zero = np.zeros(biped.nv)

    com_in_world = biped.com(q)
    zmp_static = biped.zmp(q, zero, zero)
    print(
        f"static ZMP      [{zmp_static[0]:+.4f}, {zmp_static[1]:+.4f}] m, "
        f"CoM projection [{com_in_world[0]:+.4f}, {com_in_world[1]:+.4f}] m"
    )

    # Accelerate the whole robot forward at 0.9 m/s^2, joints still: the ZMP
    # moves backwards by z_c / g * 0.9, as the cart-table model predicts.
    com_acceleration = np.array([0.9, 0.0, 0.0])  # [m/s^2]
    a = zero.copy()
    a[:3] = pin.XYZQUATToSE3(q[:7]).rotation.T @ com_acceleration
    zmp_moving = biped.zmp(q, zero, a)
    zmp_cart = cart_table_zmp(com_in_world, com_acceleration)
    print(
        f"accelerating    ZMP [{zmp_moving[0]:+.4f}, {zmp_moving[1]:+.4f}] m, "
        f"cart-table [{zmp_cart[0]:+.4f}, {zmp_cart[1]:+.4f}] m"
    )

    for label, contacts in (("double support", ("left", "right")), ("left foot only", ("left",))):
        margin = biped.support_polygon(q, contacts).margin(zmp_moving)  # [m]
        print(f"{label:<15} margin {margin * 1000:+.1f} mm")


if __name__ == "__main__":
    main()
