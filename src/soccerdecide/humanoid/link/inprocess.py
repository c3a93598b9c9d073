"""`InProcessLink`: rcsssmj's soccer simulation built in this process (no sockets; the `mujoco` extra)."""

from __future__ import annotations

import contextlib
import logging
import math

import numpy as np

from soccerdecide.humanoid.link.messages import BALL_RADIUS, DROP_Z, LinkError, Perception
from soccerdecide.humanoid.policy import FLIP, JOINTS, KD, KP, MOTORS, NOMINAL


class InProcessLink:
    """rcsssmj's soccer simulation in this process, one T1 of team `team`, player `unum`."""

    def __init__(self, team: str = "SoccerDecide", unum: int = 1) -> None:
        try:
            from rcsssmj.games.soccer.sim.soccer_referee import SoccerReferee
            from rcsssmj.games.soccer.sim.soccer_sim import SoccerSimulation
            from rcsssmj.games.soccer.soccer_fields import create_soccer_field
            from rcsssmj.games.soccer.soccer_rules import SoccerRuleBooks, create_soccer_rule_book
            from rcsssmj.sim import perceptions as rp
            from rcsssmj.sim.actions import MotorAction
        except ImportError:
            raise LinkError(
                "the mujoco world needs rcsssmj 0.2.1, which is not installed: pip install 'soccerdecide[mujoco]'"
            ) from None
        logging.getLogger("rcsssmj").setLevel(logging.WARNING)
        self._rp = rp
        self._motor_action = MotorAction
        rules = create_soccer_rule_book(SoccerRuleBooks.SSIM.value)
        self.sim = SoccerSimulation(
            field=create_soccer_field(rules.default_field_version.value), rules=rules, referee=SoccerReferee()
        )
        if not self.sim.init():
            raise LinkError("rcsssmj could not build its soccer world")
        self.sim.step([])  # rcsssmj 0.2.1: the audio engine needs one step before players join

        class _Params:
            model_name = "T1"
            team_name = team
            player_no = unum

        # rcsssmj 0.2.1 / MuJoCo 3.5 leave uninitialised values in `ctrl` when the recompilation that adds
        # a player runs mj_forward: MuJoCo warns "Nan, Inf or huge value in CTRL" (and writes
        # MUJOCO_LOG.TXT into the working directory). That one known warning is muted; ctrl is zeroed.
        import mujoco

        previous = mujoco.get_mju_user_warning()
        muted: list[str] = []
        mujoco.set_mju_user_warning(muted.append)
        try:
            agent = self.sim.add_players([_Params()])[0]
        finally:
            mujoco.set_mju_user_warning(previous)
        if agent is None:
            raise LinkError(f"rcsssmj refused player {team} #{unum}")
        self.sim.mj_data.ctrl[:] = 0.0
        self.agent = agent
        self.team = team
        self.unum = unum
        self._prefix = agent.agent_id.prefix
        self._pending: list = []
        self._ball_radius = float(getattr(self.sim.ball, "_radius", BALL_RADIUS))
        self._fast: _FastIO | None = None

    def place_robot(self, x: float, y: float, theta: float, z: float = DROP_Z) -> None:
        """Trainer move: torso at (x, y, z) with heading theta (rad), joints reset to 0.

        In-process the drop is also made reproducible: the motors get the policy's nominal pose as
        target (not whatever the last action was) and MuJoCo's solver warm start is cleared, so the
        same placement and the same commands give the same trajectory whatever ran before.
        """
        half = theta / 2.0
        self.sim.request_place_player(self.unum, self.team, (x, y, z), (math.cos(half), 0.0, 0.0, math.sin(half)))
        self._pending = []
        for m, v in zip(MOTORS, FLIP * NOMINAL, strict=True):
            self.sim.ctrl_motor(self._prefix + m, float(v), 0.0, KP, KD, 0.0)
        self.sim.mj_data.qacc_warmstart[:] = 0.0

    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        self.sim.request_place_ball((x, y, self._ball_radius), vel=(vx, vy, 0.0))

    def exchange(self, targets: np.ndarray | None) -> Perception:
        """Apply the previous reply, queue `targets` as this cycle's reply, step 20 ms, perceive."""
        self.agent.set_actions(self._pending)
        fast = self._fast_io()
        if targets is None:
            self._pending = []
        else:
            self._pending = [_MotorTargets(fast, np.asarray(targets, dtype=np.float64))]
        self.sim.step([])
        return fast.perceive()

    def exchange_reference(self, targets: np.ndarray | None) -> Perception:
        """`exchange` through rcsssmj's own actions and perceptions (23 `MotorAction`s, then
        `generate_perceptions`): what the fast path reproduces to the bit (tests compare the two)."""
        self.agent.set_actions(self._pending)
        if targets is None:
            self._pending = []
        else:
            ma = self._motor_action
            pre = self._prefix
            self._pending = [
                ma(pre + m, float(v), 0.0, KP, KD, 0.0) for m, v in zip(MOTORS, targets, strict=True)
            ]
        self.sim.step([])
        self.sim.generate_perceptions()
        return self._perception()

    def first_perception(self) -> Perception:
        return self._fast_io().perceive()

    def _fast_io(self) -> _FastIO:
        """The id tables of the fast path, rebuilt when rcsssmj recompiles its model."""
        if self._fast is None or self._fast.model is not self.sim.mj_model:
            self._fast = _FastIO(self.sim, self.agent, self._ball_radius)
        return self._fast

    def _perception(self) -> Perception:
        rp = self._rp
        quat = pos = gyro = acc = None
        q = dq = None
        vision = False
        ball = None
        t = math.nan
        pm = ""
        for p in self.agent.perceptions:
            if isinstance(p, rp.JointStatePerception):
                idx = {n: i for i, n in enumerate(p.joint_names)}
                order = [idx[j] for j in JOINTS]
                q = np.radians(np.asarray(p.joint_axs, dtype=np.float64)[order])
                dq = np.radians(np.asarray(p.joint_vxs, dtype=np.float64)[order])
            elif isinstance(p, rp.OrientationPerception):
                quat = np.array([p.qw, p.qx, p.qy, p.qz], dtype=np.float64)
            elif isinstance(p, rp.PositionPerception):
                pos = np.array([p.x, p.y, p.z], dtype=np.float64)
            elif isinstance(p, rp.GyroPerception):
                gyro = np.radians([p.rx, p.ry, p.rz])
            elif isinstance(p, rp.AccelerometerPerception):
                acc = np.array([p.ax, p.ay, p.az], dtype=np.float64)
            elif isinstance(p, rp.TimePerception):
                t = float(p.time)
            elif isinstance(p, rp.VisionPerception):
                vision = True
                for o in p.obj_detections:
                    if getattr(o, "name", "") == "B":
                        ball = (float(o.distance), float(o.azimuth), float(o.inclination))
            elif hasattr(p, "play_mode"):
                pm = str(p.play_mode)
        bx, by, bz = (float(v) for v in self.sim.ball._xpos)
        return Perception(
            time=t, play_mode=pm, quat=quat, pos=pos, gyro=gyro, acc=acc, q=q, dq=dq,
            vision=vision, ball_polar=ball, true_ball=(bx, by, bz),
        )  # fmt: skip

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.sim.shutdown()


class _MotorTargets:
    """The 23 motor commands of one cycle as one rcsssmj action: what 23 `MotorAction`s write
    (`ctrl_motor`: tau 0, position target q, velocity target 0, kp and kd gains), written with index
    arrays instead of 6 named MuJoCo look-ups per motor (about a sixth of a cycle's CPU)."""

    def __init__(self, io: _FastIO, q: np.ndarray) -> None:
        self.io = io
        self.q = q

    def perform(self, ai: object) -> None:
        io = self.io
        ctrl = io.data.ctrl
        ctrl[io.tau_ids] = 0.0
        ctrl[io.pos_ids] = self.q
        ctrl[io.vel_ids] = 0.0
        io.model.actuator_gainprm[io.pos_ids, 0] = KP
        io.model.actuator_biasprm[io.pos_ids, 1] = -KP
        io.model.actuator_gainprm[io.vel_ids, 0] = KD
        io.model.actuator_biasprm[io.vel_ids, 2] = -KD


def _trunc2(vec: np.ndarray) -> np.ndarray:
    return np.trunc(vec * 100) / 100.0


def _trunc3(vec: np.ndarray) -> np.ndarray:
    return np.trunc(vec * 1000) / 1000.0


class _FastIO:
    """Our one agent's perception read straight from MuJoCo's arrays, as rcsssmj 0.2.1's
    `generate_perceptions` computes it (the same numpy operations on the same values, so the same
    bits: joint angles and rates, gyro, accelerometer to 2 digits in degrees; torso quaternion and
    position to 3 digits; the ball seen every 2nd frame within +-60 deg), without its per-sensor
    named look-ups and perception objects (about a third of a cycle's CPU). Only what `Perception`
    holds is computed; no other agent exists in this world."""

    def __init__(self, sim, agent, ball_radius: float) -> None:
        import mujoco

        self.sim = sim
        self.model = sim.mj_model
        self.data = sim.mj_data
        m = self.model
        self.tau_ids = np.array([m.actuator(agent.agent_id.prefix + n + "_tau").id for n in MOTORS])
        self.pos_ids = np.array([m.actuator(agent.agent_id.prefix + n + "_pos").id for n in MOTORS])
        self.vel_ids = np.array([m.actuator(agent.agent_id.prefix + n + "_vel").id for n in MOTORS])
        prefix_length = len(agent.agent_id.prefix)
        kinds = mujoco.mjtSensor
        jpos, jvel, names = [], [], []
        self.gyro = self.acc = self.quat = self.pos = None
        for spec in agent.spec.sensors:
            sensor = m.sensor(spec.name)
            adr = int(sensor.adr[0])
            if spec.type == kinds.mjSENS_JOINTPOS:
                names.append(spec.name[prefix_length:])
                jpos.append(adr)
            elif spec.type == kinds.mjSENS_JOINTVEL:
                jvel.append(adr)
            elif spec.type == kinds.mjSENS_GYRO:
                self.gyro = slice(adr, adr + 3)
            elif spec.type == kinds.mjSENS_ACCELEROMETER:
                self.acc = slice(adr, adr + 3)
            elif spec.type == kinds.mjSENS_FRAMEQUAT:
                self.quat = slice(adr, adr + 4)
            elif spec.type == kinds.mjSENS_FRAMEPOS:
                self.pos = slice(adr, adr + 3)
        index = {n: i for i, n in enumerate(names)}
        order = [index[j] for j in JOINTS]
        self.jpos = np.array(jpos)
        self.jvel = np.array(jvel)
        self.order = np.array(order)
        markers = [*sim._world_markers, *agent.markers]
        self.marker_sites = np.array([m.site(site).id for site, _ in markers])
        self.ball_columns = [i for i, (_, label) in enumerate(sim._world_markers) if label == "B"]
        self.camera = m.site(agent.agent_id.prefix + "camera").id

    def perceive(self) -> Perception:
        sim, d = self.sim, self.data
        sd = d.sensordata
        q = np.radians(_trunc2(np.degrees(sd[self.jpos]))[self.order])
        dq = np.radians(_trunc2(np.degrees(sd[self.jvel]))[self.order])
        gyro = np.radians(_trunc2(np.degrees(sd[self.gyro]))) if self.gyro is not None else None
        acc = _trunc2(sd[self.acc]).astype(np.float64) if self.acc is not None else None
        quat = _trunc3(sd[self.quat]).astype(np.float64) if self.quat is not None else None
        pos = _trunc3(sd[self.pos]).astype(np.float64) if self.pos is not None else None
        t = int(d.time * 100) / 100.0
        pm = str(getattr(sim._generate_game_state_perception(), "play_mode", ""))
        vision = sim._frame_id % sim.vision_interval == 0
        ball = None
        if vision:
            obj_pos = d.site_xpos[self.marker_sites].T.astype(np.float64)
            camera_pos = d.site_xpos[self.camera].astype(np.float64)
            camera_rot = d.site_xmat[self.camera].astype(np.float64).reshape((3, 3))
            local = np.matmul(camera_rot.T, obj_pos - camera_pos[:, np.newaxis])
            azimuths = _trunc2(np.degrees(np.atan2(local[1], local[0])))
            distances = np.linalg.norm(local, axis=0)
            elevations = _trunc2(np.degrees(np.asin(local[2] / distances)))
            distances = _trunc2(distances)
            for i in self.ball_columns:
                if -60 <= azimuths[i] <= 60 and -60 <= elevations[i] <= 60:
                    ball = (float(distances[i]), float(azimuths[i]), float(elevations[i]))
        bx, by, bz = (float(v) for v in sim.ball._xpos)
        return Perception(
            time=t, play_mode=pm, quat=quat, pos=pos, gyro=gyro, acc=acc, q=q, dq=dq,
            vision=vision, ball_polar=ball, true_ball=(bx, by, bz),
        )  # fmt: skip
