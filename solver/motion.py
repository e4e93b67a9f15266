"""Wall kinematics: what a plane does over time.

A motion is either a *translation* of the plane along a fixed unit ``axis`` (a piston) or a
*rotation* about a hinge (a flap hinged on the floor; angle positive when the top of the wall
moves toward +x). Every motion reports, at a time t, its offset (m, or rad), velocity and
acceleration. ``Commanded`` is stateful: it is advanced sub-step by sub-step by the simulation.
"""
import math
from dataclasses import dataclass, field

TRANSLATE = "translate"
ROTATE = "rotate"


def _positive(name, value, allow_inf=False):
    if not (isinstance(value, (int, float)) and value > 0 and (allow_inf or math.isfinite(value))):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")


def smooth_ramp(t, t_ramp):
    """(r, dr/dt, d2r/dt2) of a half-cosine ramp from 0 at t=0 to 1 at t=t_ramp."""
    if t_ramp <= 0 or t >= t_ramp:
        return 1.0, 0.0, 0.0
    if t <= 0:
        return 0.0, 0.0, 0.0
    w = math.pi / t_ramp
    return 0.5 * (1 - math.cos(w * t)), 0.5 * w * math.sin(w * t), 0.5 * w * w * math.cos(w * t)


class Motion:
    """Base: a static wall. ``kind`` is TRANSLATE or ROTATE."""
    kind = TRANSLATE

    def at(self, t):
        """(offset, velocity, acceleration) at time t (s)."""
        return 0.0, 0.0, 0.0

    def max_speed(self):
        """Upper bound of |velocity| (m/s or rad/s), used for the time step and c0."""
        return 0.0

    def max_offset(self):
        """Upper bound of |offset| (m or rad), used to size the domain."""
        return 0.0

    def reset(self):
        pass

    def state(self):
        """What evolves in the motion, as plain values (``Simulation.snapshot`` saves it, the
        environments' settling cache stores it as JSON)."""
        return self.__dict__.copy()

    def set_state(self, state):
        self.__dict__.update(state)


class Static(Motion):
    def __repr__(self):
        return "Static()"


@dataclass
class Sine(Motion):
    """Sinusoidal wall: offset = amplitude * r(t) * sin(2 pi t / period), with a half-cosine
    ramp r over ``ramp`` seconds (default one period) so the wall starts from rest.

    For a piston the amplitude is stroke/2 (m); for a flap it is the angle (rad) that gives
    stroke/2 at the still-water level: ``atan(stroke / (2 (depth - hinge_height)))``."""
    amplitude: float
    period: float
    kind: str = TRANSLATE
    ramp: float = None
    phase: float = 0.0
    start: float = 0.0          # s: the wall rests until then

    def __post_init__(self):
        _positive("period", self.period)
        if not (math.isfinite(self.amplitude) and self.amplitude >= 0):
            raise ValueError(f"amplitude must be >= 0 and finite, got {self.amplitude!r}")
        if self.kind not in (TRANSLATE, ROTATE):
            raise ValueError(f"kind must be {TRANSLATE!r} or {ROTATE!r}, got {self.kind!r}")
        if self.kind == ROTATE and self.amplitude >= math.pi / 3:
            raise ValueError(f"flap amplitude must be below pi/3 rad, got {self.amplitude!r}")
        if self.ramp is None:
            self.ramp = self.period
        if self.ramp < 0:
            raise ValueError(f"ramp must be >= 0 s, got {self.ramp!r}")

    def at(self, t):
        t = t - self.start
        if t <= 0:
            return 0.0, 0.0, 0.0
        w = 2 * math.pi / self.period
        r, dr, ddr = smooth_ramp(t, self.ramp)
        s, c = math.sin(w * t + self.phase), math.cos(w * t + self.phase)
        A = self.amplitude
        return (A * r * s, A * (dr * s + r * w * c), A * (ddr * s + 2 * dr * w * c - r * w * w * s))

    def max_speed(self):
        # the ramp adds A dr/dt = A pi / (2 ramp) at most to A w: with the default one-period
        # ramp the peak is below 1.25 A w; 1.5 A w bounds it for ramps down to half a period
        return 2 * math.pi / self.period * self.amplitude * 1.5

    def max_offset(self):
        return self.amplitude


@dataclass
class Prescribed(Motion):
    """Any motion given as a function of time: ``offset(t)``; velocity and acceleration by
    central differences unless ``velocity(t)`` is given."""
    offset: callable
    kind: str = TRANSLATE
    velocity: callable = None
    speed_bound: float = 1.0
    offset_bound: float = 0.0
    eps: float = 1e-5

    def __post_init__(self):
        if not callable(self.offset):
            raise ValueError("offset must be a callable offset(t)")
        if self.kind not in (TRANSLATE, ROTATE):
            raise ValueError(f"kind must be {TRANSLATE!r} or {ROTATE!r}, got {self.kind!r}")

    def at(self, t):
        e = self.eps
        x = float(self.offset(t))
        if self.velocity is not None:
            v = float(self.velocity(t))
            a = (float(self.velocity(t + e)) - float(self.velocity(t - e))) / (2 * e)
        else:
            xp, xm = float(self.offset(t + e)), float(self.offset(t - e))
            v = (xp - xm) / (2 * e)
            a = (xp - 2 * x + xm) / (e * e)
        return x, v, a

    def max_speed(self):
        return self.speed_bound

    def max_offset(self):
        return self.offset_bound


@dataclass
class Commanded(Motion):
    """A wall driven by a velocity command set between calls to ``Simulation.advance``.

    ``command(u, duration)`` asks for velocity ``u`` (m/s, or rad/s for a flap); the velocity
    ramps linearly from its current value to ``u`` over ``duration`` seconds (no jumps), with the
    slope capped at ``max_accel``, the speed at ``max_speed`` and the offset at ``+-max_offset``
    (the wall brakes at ``max_accel`` so it stops at the end of its stroke). These are the limits
    of a real wavemaker's actuator."""
    max_offset_: float
    max_speed_: float
    max_accel: float
    kind: str = TRANSLATE
    _x: float = field(default=0.0, repr=False)
    _v: float = field(default=0.0, repr=False)
    _a: float = field(default=0.0, repr=False)
    _t: float = field(default=0.0, repr=False)
    _v0: float = field(default=0.0, repr=False)
    _u: float = field(default=0.0, repr=False)
    _t0: float = field(default=0.0, repr=False)
    _dur: float = field(default=1e-9, repr=False)

    def __post_init__(self):
        _positive("max_offset", self.max_offset_)
        _positive("max_speed", self.max_speed_)
        _positive("max_accel", self.max_accel)
        if self.kind not in (TRANSLATE, ROTATE):
            raise ValueError(f"kind must be {TRANSLATE!r} or {ROTATE!r}, got {self.kind!r}")

    def reset(self, t=0.0):
        self._x = self._v = self._a = self._v0 = self._u = 0.0
        self._t = self._t0 = t
        self._dur = 1e-9

    def command(self, u, duration):
        if not math.isfinite(u):
            raise ValueError(f"velocity command must be finite, got {u!r}")
        _positive("duration", duration)
        self._v0 = self._v
        self._u = max(-self.max_speed_, min(self.max_speed_, float(u)))
        self._t0 = self._t
        self._dur = float(duration)

    def _target(self, t):
        f = min(max((t - self._t0) / self._dur, 0.0), 1.0)
        return self._v0 + (self._u - self._v0) * f

    def advance_to(self, t):
        dt = t - self._t
        if dt <= 0:
            return self._x, self._v, self._a
        v_old, x_old = self._v, self._x
        a = self.max_accel
        v = max(-self.max_speed_, min(self.max_speed_, self._target(t)))
        # brake so the wall stops inside its stroke: the largest v with v^2 <= 2 a R, R the room
        # left *after* this step's travel, x_old + (v_old + v) dt / 2. A state with v^2 <= 2 a R
        # stays so under full deceleration (whatever the next dt), so the acceleration limit
        # below never undoes it and the wall never reaches past its stroke: the position clamp
        # is round-off only, and the velocity integrates to the position exactly
        ad = a * dt
        room_hi = self.max_offset_ - x_old - 0.5 * v_old * dt
        room_lo = self.max_offset_ + x_old + 0.5 * v_old * dt
        v = min(v, 0.5 * (-ad + math.sqrt(max(ad * ad + 8.0 * a * room_hi, 0.0))))
        v = max(v, -0.5 * (-ad + math.sqrt(max(ad * ad + 8.0 * a * room_lo, 0.0))))
        v = min(max(v, v_old - ad), v_old + ad)     # acceleration limit last
        x = x_old + 0.5 * (v_old + v) * dt
        x = max(-self.max_offset_, min(self.max_offset_, x))
        self._a = (v - v_old) / dt
        self._x, self._v, self._t = x, v, t
        return x, v, self._a

    def at(self, t):
        return self.advance_to(t)

    def current(self):
        """(offset, velocity, acceleration) where the wall is now (after the last step)."""
        return self._x, self._v, self._a

    def max_speed(self):
        return self.max_speed_

    def max_offset(self):
        return self.max_offset_
