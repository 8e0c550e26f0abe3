// seed_right_leg.vh — the seed paper's right-leg animation, redone in .vh.
//
// Shows: a skeleton whose root is a limb rather than a whole body, a root that only
// translates, a rest orientation (`orient`) on a child joint, and a looping keyframed
// motion whose key times are cycle fractions.
//
// The seed (Tu, Jiang & Liu 2006, section 4; see shared/seed/DIGEST.md) animates the
// right leg in VRML97 with
//     DEF RLeg Transform { translation 156.7 -261 2.336  rotation 0 -1 0 -1.571 ... }
//     TimeSensor        { cycleInterval 3.333  loop TRUE }
//     PositionInterpolator { key [ 0, 0.39, 0.42, ... 0.72 ]  keyValue [ 13 positions ] }
//     ROUTE TIMER.fraction_changed TO POS-INTERP.set_fraction
//     ROUTE POS-INTERP.value_changed TO RLeg.set_translation
// Its numbers are in centimetre-like scene units, so they are written here in cm
// (156.7 cm = 1.567 m). The motion below has the same duration (3.333 s), loops, is
// linear, and has the same 13 keys at the same cycle fractions with the same values,
// as translations tx ty tz of the root. After the last key (0.72 cycle) the leg rests at
// its start position until the cycle ends, as the VRML TimeSensor does.
//
// Why the rotation is not on the root: a VRML Transform applies its rotation to its
// children and then translates them, so the interpolated translation is in the PARENT's
// (world) frame, unrotated. A .vh joint applies its rest orientation BEFORE its DOFs
// (world = parent * [rest rotation | offset] * DOFs), so `orient (0, -1, 0) -1.571 rad`
// on the root would turn the root's tx/ty/tz axes too, and the leg would travel along
// the wrong world axes (156.7 cm of "tx" would go along world -Z). So the root `r_leg`
// carries only the translation DOFs, with no orientation, exactly like the VRML
// `translation` field; its child `r_hip` sits at offset (0, 0, 0) and carries the
// Transform's `rotation` as its rest orientation, so everything below it is turned by
// -1.571 rad about -Y (= +90 deg about +Y: the leg faces world +X) and the
// translations still come out in world axes.
//
// The leg's own proportions are those of the stdlib Humanoid (seed Table 1: thigh
// 0.211 H, shank 0.237 H); its masses, COMs and radii of gyration are Winter's (Table
// 4.1), like the stdlib's: the seed's Table 1 COMs do not fit its radii (see section 4
// of stdlib/humanoid.vh). The seed's leg is driven only by the
// root translation, so the leg joints are declared (with AAOS limits) but not animated.
// Sign conventions (this leg is declared directly, not mirrored; joint frames are the
// rotated r_hip frame, in which the leg faces local +Z):
//   rx > 0 swings a hanging segment backward: hip flexion < 0, knee flexion > 0,
//   ankle plantarflexion > 0; rz > 0 swings it toward local +X, i.e. medially for a right
//   leg: hip adduction > 0; ry > 0 turns local +Z toward +X: internal rotation > 0 here.

skeleton SeedRightLeg(height = 1.75 m, body_mass = 70 kg) {
    joint r_leg root {              // the VRML `RLeg` Transform's translation
        at (0, 0, 0) m
        dof tx, ty, tz
    }

    joint r_hip of r_leg {          // the Transform's rotation 0 -1 0 -1.571
        at (0, 0, 0) m
        orient (0, -1, 0) -1.571 rad
        dof rx [-120 deg, 30 deg],  // flexion (< 0) / extension
            rz [-45 deg, 30 deg],   // abduction (< 0 on the right) / adduction
            ry [-45 deg, 45 deg]    // external / internal rotation
        segment r_thigh {
            length 0.211 H
            mass 0.100 BM           // Winter Table 4.1, as in stdlib/humanoid.vh
            com 0.433
            gyration 0.540 about proximal
        }
    }

    joint r_knee of r_hip {
        at end
        dof rx [0 deg, 135 deg]
        segment r_calf {
            length 0.237 H
            mass 0.0465 BM          // Winter Table 4.1
            com 0.433
            gyration 0.528 about proximal
        }
    }

    joint r_talocrural of r_knee {
        at end
        dof rx [-20 deg, 50 deg]
        segment r_foot {
            length 0.065 H
            direction (0, -0.6, 0.8)
            mass 0.0145 BM
            com 0.50
            gyration 0.690 about proximal
            site r_forefoot_tip at (0, -0.039, 0.112) H  // toe tip: 0.060 H beyond the ball
        }
    }
}

motion seed_right_leg of SeedRightLeg {
    duration 3.333 s
    loop
    interpolate linear

    key 0 cycle    { r_leg.tx = 156.7 cm; r_leg.ty = -261 cm;   r_leg.tz = 2.336 cm }
    key 0.39 cycle { r_leg.tx = 156.7 cm; r_leg.ty = -261 cm;   r_leg.tz = 2.336 cm }
    key 0.42 cycle { r_leg.tx = 153.4 cm; r_leg.ty = -258.4 cm; r_leg.tz = 2.336 cm }
    key 0.45 cycle { r_leg.tx = 140.6 cm; r_leg.ty = -249.9 cm; r_leg.tz = 2.336 cm }
    key 0.48 cycle { r_leg.tx = 126.9 cm; r_leg.ty = -244.8 cm; r_leg.tz = 2.336 cm }
    key 0.51 cycle { r_leg.tx = 113.8 cm; r_leg.ty = -251.1 cm; r_leg.tz = 2.336 cm }
    key 0.54 cycle { r_leg.tx = 103.5 cm; r_leg.ty = -260.1 cm; r_leg.tz = 2.336 cm }
    key 0.57 cycle { r_leg.tx = 105.9 cm; r_leg.ty = -257.8 cm; r_leg.tz = 2.336 cm }
    key 0.6 cycle  { r_leg.tx = 118.4 cm; r_leg.ty = -248 cm;   r_leg.tz = 2.336 cm }
    key 0.63 cycle { r_leg.tx = 131 cm;   r_leg.ty = -245.5 cm; r_leg.tz = 2.336 cm }
    key 0.66 cycle { r_leg.tx = 145.4 cm; r_leg.ty = -252.9 cm; r_leg.tz = 2.336 cm }
    key 0.69 cycle { r_leg.tx = 155.8 cm; r_leg.ty = -260.3 cm; r_leg.tz = 2.336 cm }
    key 0.72 cycle { r_leg.tx = 156.7 cm; r_leg.ty = -261 cm;   r_leg.tz = 2.336 cm }
}
