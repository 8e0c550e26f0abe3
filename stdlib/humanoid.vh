// humanoid.vh — the standard virtual human of vhdsl (`use humanoid`).
//
// Skeleton `Humanoid(height, body_mass)`: the seed paper's model (Tu, Jiang & Liu 2006,
// "Modelling and Simulation of Virtual Moving Human": 17 joints, 37 DOF, tree rooted at
// the pelvis), built with H-Anim LOA-1 joint names (ISO/IEC 19774-1:2019 names:
// humanoid_root, l_talocrural, l_radiocarpal, ...). Every length scales with `height`
// (unit H) and every mass with `body_mass` (unit BM), so `Humanoid(height = 1.62 m,
// body_mass = 55 kg)` is a smaller person with the same proportions.
//
// ---------------------------------------------------------------------------------
// 1. Joints and DOF allocation (17 joints, 37 DOF)
// ---------------------------------------------------------------------------------
//   joint            parent          DOFs (in order)       n    segment (proximal -> distal)
//   humanoid_root    -               tx ty tz rx ry rz     6    pelvis   root -> vl5
//   vl5              humanoid_root   rx rz                 2    l5       vl5 -> skullbase
//   skullbase        vl5             rx rz ry              3    skull    skullbase -> vertex
//   l_hip, r_hip     humanoid_root   rx rz ry            3+3    l_thigh  hip -> knee
//   l_knee, r_knee   *_hip           rx                  1+1    l_calf   knee -> ankle
//   l_talocrural ..  *_knee          rx                  1+1    l_talus  ankle -> ball of foot
//   l_midtarsal ..   *_talocrural    rx                  1+1    l_middistal  ball -> toe tip
//   l_shoulder ..    vl5             rx rz ry            3+3    l_upperarm  shoulder -> elbow
//   l_elbow ..       *_shoulder      rx ry               2+2    l_forearm   elbow -> wrist
//   l_radiocarpal .. *_elbow         rz rx               2+2    l_carpal    wrist -> fingertip
//                                                       ----
//                                                        37  (1 + 1 + 1 + 2 x 7 = 17 joints)
//
// Why this split: the root needs its full 6 (the seed moves the body by translating and
// turning the pelvis). Left and right are mirror copies, so the limbs always add an even
// number of DOFs; 37 is odd, hence root + vl5 + skullbase must be odd and one of the two
// spine joints gets 2 DOFs. vl5 is the lumbosacral joint, whose axial rotation is small
// (about 1-2 deg per lumbar level, White & Panjabi 1990) — it keeps flexion/extension and
// lateral bending; whole-body heading comes from humanoid_root.ry. skullbase stands for
// the whole neck at LOA-1 and keeps all three (nod, tilt, turn). Per side, each DOF is a
// real articulation of the joint named: hip ball-and-socket 3; knee hinge 1; talocrural
// hinge 1 (inversion/eversion belongs to the subtalar joint, LOA-2 and up); toe break 1;
// shoulder 3; elbow 2 (humero-ulnar flexion + radio-ulnar pronation/supination, there is
// no separate forearm-twist joint at LOA-1); wrist 2 (flexion/extension + deviation).
//
// 2. Which of LOA-1's 18 joints is left out, and why
//   H-Anim LOA-1 has 18 joints: humanoid_root, sacroiliac, l_/r_hip, l_/r_knee,
//   l_/r_talocrural, l_/r_metatarsophalangeal_2, vl5, skullbase, l_/r_shoulder, l_/r_elbow,
//   l_/r_radiocarpal (H-Anim 1.1 Appendix A "Level of Articulation One"; 1.1 names
//   l_ankle / l_midtarsal / l_wrist). The seed roots its tree at ONE waist joint, "Pelvis", that both
//   translates the body and carries the hips; LOA-1 spends two joints on that place
//   (humanoid_root carries vl5 and sacroiliac, sacroiliac carries the hips). Merging them
//   gives 17. The merged joint keeps the name humanoid_root — the joint every H-Anim
//   animation translates — and gets the pelvis segment, so the joint left out is
//   sacroiliac (its pelvis-tilt role is taken by humanoid_root.rx/rz). No other LOA-1
//   joint could go: all others are paired (dropping one would break symmetry) or are the
//   only spine/neck joint.
//   About l_midtarsal: the LOA-1 foot joint at the ball of the foot, ~11 cm before the
//   ankle at floor level; HAnim 2.0 names it l_metatarsophalangeal_2, 1.1 and 19774:2006
//   (X3D 3.3) l_midtarsal. Humanoid claims no LOA (`profile seed`, X3D loa -1), so it keeps
//   the short name its motions use; HAnimLOA1, which claims LOA 1, has the 2.0 name. It
//   gets the range of a toe break (metatarsophalangeal joint), which is what it does.
//
// 3. Geometry (standing rest pose, H = height)
//   Straight chains use `at end`, so the seed's Table 1 distances hold exactly:
//   |hip-knee| = 0.211 H, |knee-ankle| = 0.237 H, |shoulder-elbow| = 0.202 H,
//   |elbow-wrist| = 0.151 H, hand 0.108 H.
//   The trunk (Table 1: 0.545 H, "including head and neck") is the chain pelvis + l5 +
//   skull = 0.137 + 0.332 + 0.076 = 0.545 H, split in the proportions of the H-Anim LOA-1
//   centres humanoid_root (y 0.824) -> vl5 (1.0568) -> skullbase (1.6209) -> skull_tip
//   (1.7504), scaled by 0.545 / 0.529. With the seed's short legs (0.448 H against
//   H-Anim's 0.48 H) the figure only stands exactly H tall if the trunk starts a little
//   below the hip centres — as H-Anim's own humanoid_root does (8.8 cm below its hips).
//   Floor to vertex: ankle 0.039 H + shank 0.237 + thigh 0.211 - 0.032 (hips above root)
//   + trunk 0.545 = 1.000 H. So:
//     humanoid_root at (0, 0.455, 0) H (world, standing)   vl5       at 0.592 H
//     hips          at (+-0.055, 0.032, 0) H from the root  skullbase at 0.924 H (H-Anim 1.6209 m = 0.926 H)
//     shoulders     at (+-0.112, 0.230, 0) H from vl5, i.e. 0.822 H (H-Anim 1.4376-1.4407 m)
//   Hip and shoulder x: the H-Anim LOA-1 centres (l_hip 0.0961, r_hip -0.0950,
//   l_shoulder 0.2029, r_shoulder -0.1907 m) averaged and divided by the H-Anim nominal
//   height 1.75 m. Shoulder height is H-Anim's too; the H-Anim hips are 6 cm higher than
//   here because its legs are longer than the seed's. The H-Anim z offsets (within +-4 cm,
//   posture rather than anatomy) are set to 0: the rest pose stands in the plane z = 0.
//   Foot: ankle to ball of the foot 0.065 H along (0, -0.6, 0.8) (0.039 H down = the
//   H-Anim ankle height 0.0656-0.0712 m, 0.052 H forward), toes 0.060 H forward; the ball
//   and the toe tip touch the floor y = 0.
//
// 4. Mass, centre of mass, radius of gyration
//   Masses: Winter, "Biomechanics and Motor Control of Human Movement" (Table 4.1, after
//   Dempster 1955), as fractions of body mass: hand 0.006, forearm 0.016, upper arm
//   0.028, thigh 0.100, shank 0.0465, foot 0.0145, head and neck 0.081, thorax and
//   abdomen 0.355, pelvis 0.142 (sum 1.000).
//   com and gyration of every limb segment: Winter's Table 4.1 too (C from the proximal
//   end and rho about the proximal end, fractions of the segment length), one consistent
//   source, so that the parallel-axis theorem holds (rho_proximal^2 = rho_com^2 + C^2,
//   lint VH205) and every moment of inertia is positive:
//     segment        C      rho_com  rho_proximal   (Winter 2009, Table 4.1)
//     upper arm    0.436    0.322    0.542
//     forearm      0.430    0.303    0.526
//     hand         0.506    0.297    0.587
//     thigh        0.433    0.323    0.540
//     shank        0.433    0.302    0.528
//     foot         0.50     0.475    0.690         (ankle -> ball, Winter's foot segment)
//   The seed's Table 1 pairs Winter's proximal radii with other COM positions (upper arm
//   C 0.5506, hand 0.6306: larger than rho, i.e. a negative moment about the COM, which
//   vhc would have to replace; thigh 0.455, shank 0.4049: off by 3-4 %). That table stays
//   in vhdsl as data and as the lint reference (`table seed`: lengths and masses), and
//   examples/seed_right_leg.vh keeps its numbers as the paper prints them.
//   Trunk parts: Table 1's trunk row (C 0.660, rho 0.830) describes the trunk as one rigid
//   body and cannot be shared out between three segments, so they take Winter's COMs
//   re-expressed on these segments (pelvis 0.105 from L4-L5 -> 0.895 from the root end;
//   thorax-abdomen 0.37 from L4-L5 over C7-L5 -> ~0.28 of vl5 -> skullbase; head COM at the
//   ear canal, ~1.4 cm above the skullbase -> 0.1 of the skull) and no radius of gyration.
//   The toe segment's mass is inside Winter's foot; it has none of its own.
//
// 5. Sign conventions (right-handed rotations; +X left, +Y up, +Z forward; every joint's
//    rest frame is parallel to the world frame, so rx/ry/rz are about left/up/forward)
//   rx > 0 carries +Y toward +Z: a segment that HANGS down swings BACKWARD, one that
//          points UP tips FORWARD.
//          hip: flexion (thigh forward) < 0        knee: flexion (shank back) > 0
//          talocrural: plantarflexion > 0, dorsiflexion < 0
//          midtarsal: toe flexion > 0, toe extension (push-off) < 0
//          shoulder: flexion (arm forward/up) < 0  elbow: flexion < 0
//          radiocarpal rx: ulnar deviation > 0 (palms face the thighs at rest, so the
//          thumb side is forward), radial deviation < 0
//          vl5, skullbase: flexion (bend forward, nod) > 0, extension < 0
//   rz > 0 carries +X toward +Y: a left limb that hangs down swings out to the LEFT.
//          l_hip, l_shoulder: abduction > 0        l_radiocarpal: extension > 0, flexion < 0
//          vl5, skullbase: rz > 0 bends to the RIGHT (-X)
//   ry > 0 carries +Z toward +X (turns the front to the left).
//          l_hip, l_shoulder: external rotation > 0    l_elbow: supination > 0
//          humanoid_root, skullbase: ry > 0 turns the body / head to its left
//   The right side is `mirror`ed from the left: the same value on l_ and r_ gives the
//   mirror-image pose (r_hip.rz > 0 is abduction too), and the limits are the same.
//
// 6. Ranges of motion: the AAOS averages ("Joint Motion: Method of Measuring and
//    Recording", American Academy of Orthopaedic Surgeons 1965; reprinted in Greene &
//    Heckman, "The Clinical Measurement of Joint Motion", AAOS 1994):
//   hip flexion 120, extension 30, abduction 45, adduction 30, internal/external rotation
//   45/45; knee flexion 135, extension 0; ankle dorsiflexion 20, plantarflexion 50; first
//   MTP extension 70, flexion 45; shoulder flexion 180, extension 60, abduction 180,
//   internal rotation 70, external rotation 90 (adduction across the front, not an AAOS
//   item, limited to 30); elbow flexion 150, extension 0; forearm pronation 80, supination
//   80; wrist flexion 80, extension 70, radial deviation 20, ulnar deviation 30;
//   thoracolumbar spine (vl5) flexion 80, extension 25, lateral bending 35; cervical spine
//   (skullbase) flexion 45, extension 45, lateral bending 45, rotation 60.
//   The root is unlimited.
//
// 7. Sites: skull_tip (vertex), l_/r_hand_tip (end of the hand, the H-Anim 2.0 name of the
//    fingertip site), l_/r_forefoot_tip (end of the toes, H-Anim 2.0 name).

skeleton Humanoid(height = 1.75 m, body_mass = 70 kg) {
    table seed
    // `vhc lint` checks the seed's 17 joints / 37 DOF. Not `profile hanim_loa1`: the
    // names are LOA-1's, but sacroiliac is merged into humanoid_root (see 2.).
    profile seed

    // ---------------------------------------------------------------- pelvis and spine
    joint humanoid_root root {
        at (0, 0.455, 0) H          // 0.039 + 0.237 + 0.211 - 0.032 H: feet on the floor
        dof tx, ty, tz, rx, ry, rz  // translation in the world frame, then heading/tilt
        segment pelvis {
            length 0.137 H
            direction (0, 1, 0)
            mass 0.142 BM
            com 0.895
        }
    }

    joint vl5 of humanoid_root {
        at end
        dof rx [-25 deg, 80 deg],   // extension / flexion (bend forward > 0)
            rz [-35 deg, 35 deg]    // lateral bending (to the right > 0)
        segment l5 {                // thorax, abdomen and neck (H-Anim 2.0 segment name)
            length 0.332 H
            direction (0, 1, 0)
            mass 0.355 BM
            com 0.28
        }
    }

    joint skullbase of vl5 {
        at end
        dof rx [-45 deg, 45 deg],   // extension / flexion (nod forward > 0)
            rz [-45 deg, 45 deg],   // lateral bending (to the right > 0)
            ry [-60 deg, 60 deg]    // rotation (turn to the left > 0)
        segment skull {
            length 0.076 H
            direction (0, 1, 0)
            mass 0.081 BM           // head and neck
            com 0.1
            site skull_tip at end
        }
    }

    // ---------------------------------------------------------------- left leg
    joint l_hip of humanoid_root {
        at (0.055, 0.032, 0) H
        dof rx [-120 deg, 30 deg],  // flexion (< 0) / extension
            rz [-30 deg, 45 deg],   // adduction / abduction (> 0)
            ry [-45 deg, 45 deg]    // internal / external rotation (> 0)
        segment l_thigh {
            length 0.211 H
            mass 0.100 BM           // Winter Table 4.1 thigh
            com 0.433
            gyration 0.540 about proximal
        }
    }

    joint l_knee of l_hip {
        at end                      // |hip-knee| = 0.211 H
        dof rx [0 deg, 135 deg]     // flexion (> 0)
        segment l_calf {
            length 0.237 H
            mass 0.0465 BM          // Winter Table 4.1 leg (shank)
            com 0.433
            gyration 0.528 about proximal
        }
    }

    joint l_talocrural of l_knee {
        at end                      // |knee-ankle| = 0.237 H
        dof rx [-20 deg, 50 deg]    // dorsiflexion (< 0) / plantarflexion (> 0)
        segment l_talus {           // hindfoot: ankle -> ball of the foot
            length 0.065 H
            direction (0, -0.6, 0.8)
            mass 0.0145 BM          // Winter Table 4.1 foot
            com 0.50
            gyration 0.690 about proximal
        }
    }

    joint l_midtarsal of l_talocrural {
        at end
        dof rx [-70 deg, 45 deg]    // toe extension (< 0, push-off) / flexion
        segment l_middistal {       // the toes
            length 0.060 H
            direction (0, 0, 1)
            site l_forefoot_tip at end
        }
    }

    mirror l_hip                    // r_hip, r_knee, r_talocrural, r_midtarsal

    // ---------------------------------------------------------------- left arm
    joint l_shoulder of vl5 {
        at (0.112, 0.230, 0) H
        dof rx [-180 deg, 60 deg],  // flexion (< 0, arm forward and up) / extension
            rz [-30 deg, 180 deg],  // adduction / abduction (> 0, arm out to the side)
            ry [-70 deg, 90 deg]    // internal / external rotation (> 0)
        segment l_upperarm {
            length 0.202 H
            mass 0.028 BM           // Winter Table 4.1 upper arm
            com 0.436
            gyration 0.542 about proximal
        }
    }

    joint l_elbow of l_shoulder {
        at end                      // |shoulder-elbow| = 0.202 H
        dof rx [-150 deg, 0 deg],   // flexion (< 0)
            ry [-80 deg, 80 deg]    // pronation / supination (> 0)
        segment l_forearm {
            length 0.151 H
            mass 0.016 BM           // Winter Table 4.1 forearm
            com 0.430
            gyration 0.526 about proximal
        }
    }

    joint l_radiocarpal of l_elbow {
        at end                      // |elbow-wrist| = 0.151 H
        dof rz [-80 deg, 70 deg],   // flexion (< 0, palm side) / extension
            rx [-20 deg, 30 deg]    // radial (< 0) / ulnar (> 0) deviation
        segment l_carpal {          // the hand (H-Anim 2.0 segment name)
            length 0.108 H
            mass 0.006 BM           // Winter Table 4.1 hand
            com 0.506
            gyration 0.587 about proximal
            site l_hand_tip at end
        }
    }

    mirror l_shoulder               // r_shoulder, r_elbow, r_radiocarpal
}
