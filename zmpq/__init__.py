"""zmpq: biped walking control with ZMP preview control, a QP stabilizer and
forgetting Q-learning joint modules."""

from zmpq.biped import Biped
from zmpq.description import RobotDescription, known_robots, load_description
from zmpq.exceptions import (
    FrameNotFoundError,
    InvalidInputError,
    InvalidParameterError,
    JointCountError,
    RobotDescriptionError,
    UnknownChoiceError,
    ZmpqError,
)
from zmpq.support import SupportPolygon
from zmpq.zmp import cart_table_zmp, center_of_pressure, contact_cop, multibody_zmp

__version__ = "0.1.0"

__all__ = [
    "Biped",
    "FrameNotFoundError",
    "InvalidInputError",
    "InvalidParameterError",
    "JointCountError",
    "RobotDescription",
    "RobotDescriptionError",
    "SupportPolygon",
    "UnknownChoiceError",
    "ZmpqError",
    "cart_table_zmp",
    "center_of_pressure",
    "contact_cop",
    "known_robots",
    "load_description",
    "multibody_zmp",
]
