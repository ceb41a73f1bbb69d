"""The regular lattice in MuJoCo, for scale: the same scene as `aquamilr run
scenarios/regular_lattice.json` (six capsule links of 11 cm and 6.8 cm width, 1.2 kg, pinned by
five hinges driven along the serpenoid gait at A = 55 deg, xi = 0.6, omega = 0.05 Hz by position
servos; the 85 posts of the 2 m x 2 m triangular lattice, 9 cm wide, 25 cm apart; water of density
1000 through MuJoCo's ellipsoid fluid model), stepped at 1 ms for SECONDS of simulated time.
Prints the wall time of the stepping, s. Used by benches/whole_process.sh; needs `pip install
mujoco`."""

import math
import sys
import time

import mujoco

SECONDS = float(sys.argv[1]) if len(sys.argv) > 1 else 60.0


def posts():
    spacing, region = 0.25, 2.0
    pitch = spacing * math.sqrt(3) / 2
    columns = int(region / spacing + 1e-9) + 1
    rows = int(region / pitch + 1e-9) + 1
    x0 = (region - (columns - 1) * spacing) / 2
    y0 = (region - (rows - 1) * pitch) / 2
    out = []
    for row in range(rows):
        shift = spacing / 2 if row % 2 else 0.0
        for column in range(columns):
            x = x0 + shift + column * spacing
            if x <= region + 1e-9:
                out.append((x, y0 + row * pitch))
    return out


def scene():
    link, radius, mass = 0.11, 0.034, 0.2
    geoms = "".join(
        f'<geom type="cylinder" size="0.045 0.1" pos="{x} {y} 0" contype="2" conaffinity="1"/>'
        for x, y in posts()
    )
    body = ""
    for k in range(6):
        joint = (
            '<joint type="slide" axis="1 0 0"/><joint type="slide" axis="0 1 0"/><joint type="hinge" axis="0 0 1"/>'
            if k == 0
            else f'<joint name="j{k}" type="hinge" axis="0 0 1" range="-80 80"/>'
        )
        pos = "0.6 1.0 0" if k == 0 else f"{-link} 0 0"
        body += (
            f'<body pos="{pos}">{joint}'
            f'<geom type="capsule" fromto="0 0 0 {-link} 0 0" size="{radius}" mass="{mass}" '
            f'fluidshape="ellipsoid" contype="1" conaffinity="2"/>'
        )
    body += "</body>" * 6
    actuators = "".join(f'<position joint="j{k}" kp="5" kv="0.2"/>' for k in range(1, 6))
    return (
        f'<mujoco><option timestep="0.001" gravity="0 0 0" density="1000" viscosity="0.0009"/>'
        f"<worldbody>{geoms}{body}</worldbody><actuator>{actuators}</actuator></mujoco>"
    )


model = mujoco.MjModel.from_xml_string(scene())
data = mujoco.MjData(model)
amplitude, xi, omega = math.radians(55), 0.6, 0.05
steps = int(SECONDS / model.opt.timestep)
started = time.perf_counter()
for step in range(steps):
    t = step * model.opt.timestep
    for k in range(5):
        data.ctrl[k] = amplitude * math.sin(2 * math.pi * xi * (k + 1) / 5 - 2 * math.pi * omega * t)
    mujoco.mj_step(model, data)
print(f"{time.perf_counter() - started:.4f}")
