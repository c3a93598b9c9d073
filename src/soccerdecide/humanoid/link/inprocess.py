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
        self.sim.generate_perceptions()
        return self._perception()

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
