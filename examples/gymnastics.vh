// gymnastics.vh — a short gymnastics routine on the stdlib humanoid (the seed paper's
// demonstration scene is a virtual human doing gymnastics exercises).
//
// Shows: keys at times in seconds, `interpolate slerp` (each joint's rotation is
// interpolated on the unit-quaternion sphere between keys, translations linearly),
// a `once` motion, whole-body moves that combine root rotation and translation with
// joint angles, and mirrored left/right DOFs (`l_shoulder.rz = 85 deg` and
// `r_shoulder.rz = 85 deg` raise both arms out to their own sides).
//
// The routine, 10 s:
//   0-2 s   arms raised sideways, then overhead;
//   2-5 s   forward bend with straight legs and back up to arms sideways;
//   5-7 s   side bends to the left and to the right, the opposite arm over the head;
//   7-10 s  arms forward, a squat with the heels down, and back to standing.
// Every key sets every DOF the routine moves, so each key is a complete pose.
//
// Keeping the feet planted: the body hangs from humanoid_root, so bending at the hips
// with straight legs is a forward tip of the root (humanoid_root.rx = 40 deg tips the
// trunk forward) with the hips flexed by the same angle (l_hip.rx = -40 deg), which
// keeps the thighs vertical; in the squat the hips, knees and ankles flex so that the
// foot angles add up to zero (-90 + 108 - 18 = 0 deg: feet flat). Where the pelvis
// must go for the ankles to stay put (forward bend: a few cm back and up, because the
// root pivots below the hips; squat: about 39 cm down and 24 cm back at 1.75 m) is not
// written in the keys: the `plant` constraints at the end ask for it, and vhc solves it
// (inverse kinematics at every frame, spread over time by a hierarchical B-spline
// displacement, docs/ir.md) for whatever `height` the figure has, between the keys as
// well as at them. `moving root translation` lets only the pelvis's translation make
// up for it, so the poses keep the angles written here.
//
// Sign conventions (stdlib/humanoid.vh): shoulder and hip flexion are NEGATIVE rx,
// knee flexion POSITIVE rx, ankle dorsiflexion NEGATIVE rx, trunk (vl5) and head
// (skullbase) flexion POSITIVE rx, humanoid_root.rx > 0 tips the body forward,
// shoulder rz > 0 is abduction on both sides, vl5.rz and skullbase.rz > 0 bend to the
// figure's right. All values are inside the Humanoid's limits.

use humanoid

motion gymnastics of Humanoid {
    duration 10 s
    once
    interpolate slerp

    // standing, arms at the sides
    key 0 s {
        humanoid_root.rx = 0 deg;
        vl5.rx = 0 deg; vl5.rz = 0 deg; skullbase.rx = 0 deg; skullbase.rz = 0 deg;
        l_shoulder.rx = 0 deg; l_shoulder.rz = 0 deg; r_shoulder.rx = 0 deg; r_shoulder.rz = 0 deg;
        l_hip.rx = 0 deg; l_knee.rx = 0 deg; l_talocrural.rx = 0 deg;
        r_hip.rx = 0 deg; r_knee.rx = 0 deg; r_talocrural.rx = 0 deg
    }
    // arms raised sideways to just below shoulder height, palms down (85 deg: at 90 deg
    // the shoulder's rx-rz-ry order is in gimbal lock and its angles are not unique)
    key 1 s {
        humanoid_root.rx = 0 deg;
        vl5.rx = 0 deg; vl5.rz = 0 deg; skullbase.rx = 0 deg; skullbase.rz = 0 deg;
        l_shoulder.rx = 0 deg; l_shoulder.rz = 85 deg; r_shoulder.rx = 0 deg; r_shoulder.rz = 85 deg;
        l_hip.rx = 0 deg; l_knee.rx = 0 deg; l_talocrural.rx = 0 deg;
        r_hip.rx = 0 deg; r_knee.rx = 0 deg; r_talocrural.rx = 0 deg
    }
    // arms overhead
    key 2 s {
        humanoid_root.rx = 0 deg;
        vl5.rx = 0 deg; vl5.rz = 0 deg; skullbase.rx = 0 deg; skullbase.rz = 0 deg;
        l_shoulder.rx = 0 deg; l_shoulder.rz = 170 deg; r_shoulder.rx = 0 deg; r_shoulder.rz = 170 deg;
        l_hip.rx = 0 deg; l_knee.rx = 0 deg; l_talocrural.rx = 0 deg;
        r_hip.rx = 0 deg; r_knee.rx = 0 deg; r_talocrural.rx = 0 deg
    }
    // forward bend, legs straight: pelvis tipped 40 deg (hips flexed to keep the
    //   legs vertical), spine 50 deg, hands hanging toward the floor
    key 3.5 s {
        humanoid_root.rx = 40 deg;
        vl5.rx = 50 deg; vl5.rz = 0 deg; skullbase.rx = 0 deg; skullbase.rz = 0 deg;
        l_shoulder.rx = -90 deg; l_shoulder.rz = 0 deg; r_shoulder.rx = -90 deg; r_shoulder.rz = 0 deg;
        l_hip.rx = -40 deg; l_knee.rx = 0 deg; l_talocrural.rx = 0 deg;
        r_hip.rx = -40 deg; r_knee.rx = 0 deg; r_talocrural.rx = 0 deg
    }
    // upright again, arms sideways (85 deg, as at 1 s)
    key 5 s {
        humanoid_root.rx = 0 deg;
        vl5.rx = 0 deg; vl5.rz = 0 deg; skullbase.rx = 0 deg; skullbase.rz = 0 deg;
        l_shoulder.rx = 0 deg; l_shoulder.rz = 85 deg; r_shoulder.rx = 0 deg; r_shoulder.rz = 85 deg;
        l_hip.rx = 0 deg; l_knee.rx = 0 deg; l_talocrural.rx = 0 deg;
        r_hip.rx = 0 deg; r_knee.rx = 0 deg; r_talocrural.rx = 0 deg
    }
    // side bend to the left, right arm over the head
    key 6 s {
        humanoid_root.rx = 0 deg;
        vl5.rx = 0 deg; vl5.rz = -30 deg; skullbase.rx = 0 deg; skullbase.rz = -10 deg;
        l_shoulder.rx = 0 deg; l_shoulder.rz = 10 deg; r_shoulder.rx = 0 deg; r_shoulder.rz = 160 deg;
        l_hip.rx = 0 deg; l_knee.rx = 0 deg; l_talocrural.rx = 0 deg;
        r_hip.rx = 0 deg; r_knee.rx = 0 deg; r_talocrural.rx = 0 deg
    }
    // side bend to the right, left arm over the head
    key 7 s {
        humanoid_root.rx = 0 deg;
        vl5.rx = 0 deg; vl5.rz = 30 deg; skullbase.rx = 0 deg; skullbase.rz = 10 deg;
        l_shoulder.rx = 0 deg; l_shoulder.rz = 160 deg; r_shoulder.rx = 0 deg; r_shoulder.rz = 10 deg;
        l_hip.rx = 0 deg; l_knee.rx = 0 deg; l_talocrural.rx = 0 deg;
        r_hip.rx = 0 deg; r_knee.rx = 0 deg; r_talocrural.rx = 0 deg
    }
    // upright, arms forward at shoulder height
    key 8 s {
        humanoid_root.rx = 0 deg;
        vl5.rx = 0 deg; vl5.rz = 0 deg; skullbase.rx = 0 deg; skullbase.rz = 0 deg;
        l_shoulder.rx = -90 deg; l_shoulder.rz = 0 deg; r_shoulder.rx = -90 deg; r_shoulder.rz = 0 deg;
        l_hip.rx = 0 deg; l_knee.rx = 0 deg; l_talocrural.rx = 0 deg;
        r_hip.rx = 0 deg; r_knee.rx = 0 deg; r_talocrural.rx = 0 deg
    }
    // squat, heels down: hips 90, knees 108, ankles 18 deg dorsiflexion, trunk
    //   leaning 35 deg forward, arms kept horizontal, head up
    key 9 s {
        humanoid_root.rx = 0 deg;
        vl5.rx = 35 deg; vl5.rz = 0 deg; skullbase.rx = -20 deg; skullbase.rz = 0 deg;
        l_shoulder.rx = -125 deg; l_shoulder.rz = 0 deg; r_shoulder.rx = -125 deg; r_shoulder.rz = 0 deg;
        l_hip.rx = -90 deg; l_knee.rx = 108 deg; l_talocrural.rx = -18 deg;
        r_hip.rx = -90 deg; r_knee.rx = 108 deg; r_talocrural.rx = -18 deg
    }
    // standing, arms at the sides
    key 10 s {
        humanoid_root.rx = 0 deg;
        vl5.rx = 0 deg; vl5.rz = 0 deg; skullbase.rx = 0 deg; skullbase.rz = 0 deg;
        l_shoulder.rx = 0 deg; l_shoulder.rz = 0 deg; r_shoulder.rx = 0 deg; r_shoulder.rz = 0 deg;
        l_hip.rx = 0 deg; l_knee.rx = 0 deg; l_talocrural.rx = 0 deg;
        r_hip.rx = 0 deg; r_knee.rx = 0 deg; r_talocrural.rx = 0 deg
    }

    // both feet stay where they stand, for the whole routine
    plant l_talocrural from 0 s to 10 s moving root translation
    plant r_talocrural from 0 s to 10 s moving root translation
}
