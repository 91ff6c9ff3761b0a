"""Names, paths and constants of the robot models (one place for each): the micro-hexapod, and the motors of the
authors' V-REP scene robot (:mod:`hexlib.robot.vrep_walker`)."""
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

# ---- the scene robot's motors (every prismatic joint of scenes/normal.ttt: position loop P = 0.1 at Bullet's 5 ms
# substep, max velocity 1 m/s, max force 100 N; SCENE.md §3, Joints; the table assets/vrep_walker.json)
#: V-REP's law, v_cmd = clamp(P (q* - q) / dt, ±v_max): its gain P / dt (1/s).
LAW_GAIN_S = 20.0
#: Its velocity cap (m/s).
LAW_MAX_VELOCITY = 1.0
#: The motors' force limit (N).
MOTOR_MAX_FORCE = 100.0
#: A command unit of hexlib's authors-profile commands u in the scene's joint metres: the authors send
#: setPos(-dist * bias) with dist = x + r cos θ in [0, 0.08] (x = r = 0.04, cpg_gaits.py), so q* = STROKE_M (u - 1).
STROKE_M = 0.04
