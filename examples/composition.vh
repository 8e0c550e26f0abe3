// composition.vh — motions made of other motions: the motion algebra.
//
// Shows every operation of `from <motion expression>` (docs/language.md, "Composing
// motions"), on the walk cycle of examples/walk.vh — a motion of another module, by
// `use "./walk.vh"` — and on one clip written here, a right-hand reach:
//   sequence  `a then b`, with a `crossfade` and the root carried over (`carry`);
//   repeat    `walk repeat 2 stride (0, 0, 1.1) m`: the in-place walk walks 1.1 m a
//             cycle (its feet's own advance per cycle: `vhc lint`'s foot-sliding rule,
//             VH471, finds the stance foot planted within 5 cm at this stride);
//   mask      `mask(walk, reach on r_shoulder)`: the right arm reaches, the rest walks;
//   mirror    `mirror reach`: the left hand reaches instead (the humanoid's `mirror` pairs);
//   layer     `layer(walk, mirror reach weight 50 %)`: half the reach added on top of
//             the walk (the difference from the reach's first pose);
//   blend     `blend(A { 0 s = 100 %, ... }, B { ... })`: weights keyed over time, the
//             orientations mixed on the quaternion sphere;
//   time warp `speed 90 %`, `reverse`, `trim 0 s to 0.9 s`, `offset 0.1 s`.
// `vhc compile` lowers every composed motion to plain interpolator keys (exact where
// they stay exact, sampled where not): X3D and VRML have no composition of their own.

use humanoid
use "./walk.vh"

// A right-hand reach forward and up, and back a little (1.2 s, held at its end). It
// starts slowly, in the arm pose the walk has at its heel strike.
motion reach of Humanoid {
    duration 1.2 s
    once
    interpolate slerp

    key 0 s   { r_shoulder.rx = 15 deg;  r_shoulder.rz = 6 deg;  r_shoulder.ry = 0 deg;  r_elbow.rx = -20 deg; r_radiocarpal.rz = 0 deg }
    key 0.2 s { r_shoulder.rx = 10 deg;  r_elbow.rx = -19 deg }  // eases out of the walk's arm pose
    key 0.7 s { r_shoulder.rx = -95 deg; r_shoulder.rz = 10 deg; r_shoulder.ry = 30 deg; r_elbow.rx = -10 deg; r_radiocarpal.rz = 20 deg }
    key 1.2 s { r_shoulder.rx = -80 deg; r_shoulder.rz = 12 deg; r_shoulder.ry = 20 deg; r_elbow.rx = -30 deg; r_radiocarpal.rz = 0 deg }
}

// Two slow cycles of walking forward, then a reach while walking on (the arm from
// the reach, everything else from the walk). The walk picks up where it left off and
// the reach starts in the walk's arm pose, so this seam needs no crossfade.
motion stroll of Humanoid {
    from walk speed 90 % repeat 2 stride (0, 0, 1.1) m
        then mask(walk repeat 2 stride (0, 0, 1.1) m, reach on r_shoulder)
}

// Standing: the first 0.9 s of a left-hand reach, crossfaded into a right-hand one
// (the root keeps its place, not its heading).
motion reaches of Humanoid {
    from mirror reach trim 0 s to 0.9 s then reach crossfade 0.2 s carry position
}

// A walk with half a left-hand reach layered on, blended over 1.2 s into the reach
// played backwards (from its end pose down), a tenth of a second late. The walk is in
// place (a treadmill walk), so its stance foot slides: that is allowed here.
// vhc: allow VH471 a treadmill walk
motion wave_walk of Humanoid {
    from blend(layer(walk, mirror reach weight 50 %) { 0 s = 100 %, 1.2 s = 20 % }, reverse reach offset 0.1 s { 0 s = 0 %, 1.2 s = 80 % })
}
