"""Names and paths of the micro-hexapod model (one place for each)."""
from pathlib import Path

from hexlib.gaits import LEGS

ASSET_DIR = Path(__file__).parent / "assets"
ROBOT_XML = ASSET_DIR / "hexapod.xml"

ROOT_BODY = "chassis"
ROOT_JOINT = "root"
CHASSIS_GEOM = "chassis"
TRACK_CAMERA = "track"
VERTICAL_JOINTS = tuple(f"{leg}_v" for leg in LEGS)
HORIZONTAL_JOINTS = tuple(f"{leg}_h" for leg in LEGS)
#: Actuator order equals the CPG's oscillator order: 6 vertical, then 6 horizontal.
ACTUATORS = VERTICAL_JOINTS + HORIZONTAL_JOINTS
FOOT_GEOMS = tuple(f"{leg}_foot" for leg in LEGS)
FOOT_SITES = FOOT_GEOMS

N_ACTUATORS = len(ACTUATORS)
#: Sensor layout (see the MJCF): actuator forces, actuator velocities, foot positions.
SENSOR_FORCE = slice(0, 12)
SENSOR_VELOCITY = slice(12, 24)
SENSOR_FEET = slice(24, 42)
SENSOR_XAXIS = slice(42, 45)
SENSOR_ZAXIS = slice(45, 48)
#: Added by every scene: the number of chassis–ground contacts (nonzero: the robot has fallen).
BELLY_SENSOR = "belly"
SENSOR_BELLY = slice(48, 49)

#: Leg length, hip to foot centre (m): 2.1 mm outward, 3.7 mm down.
LEG_LENGTH_M = (0.0021**2 + 0.0037**2) ** 0.5
FOOT_RADIUS_M = 0.0003
#: Standing height of the chassis centre above the ground (m).
STANDING_HEIGHT_M = 0.0055
