// hanim_loa1.vh — the H-Anim Level of Articulation 1 skeleton (`use hanim_loa1`).
//
// Skeleton `HAnimLOA1`: all 18 LOA-1 joints at the H-Anim default joint centres, for
// importing, exporting and retargeting H-Anim LOA-1 content; it declares
// `profile hanim_loa1`. For animation work with anthropometric data use `Humanoid`
// (stdlib/humanoid.vh), the seed's 17-joint version of this tree.
//
// Source of the centres: H-Anim 1.1 "Specification for a Standard Humanoid", Appendix A
// "Body Dimensions and Levels of Articulation", LOA 1 default joint centers — the same
// values as the spec's LOA-1 example JointCenters1_1_LOA1.wrl (Beitler 1999, from Badler
// et al., "Anthropometry for Computer Graphics Human Figures", UPenn MS-CIS-89-71); the
// Web3D HAnim 2.0 LOA-1 example DiamondManLOA1.x3d (ISO/IEC 19774 Annex A,
// BodyDimensionsAndLOAs) uses the same centres. Joint names are those of
// ISO/IEC 19774-1:2019 (H-Anim 2.0): HumanoidRoot -> humanoid_root, l_ankle ->
// l_talocrural, l_wrist -> l_radiocarpal, and the foot joint l_midtarsal ->
// l_metatarsophalangeal_2 (the toe break at the ball of the foot; its segment
// l_middistal -> l_tarsal_proximal_phalanx_2), so that this skeleton, which claims
// LOA 1 (X3D 4.0 `loa='1'`), is LOA-1 by the 2.0 list; `--x3d-version 3.3` writes the
// 1.1 / 19774:2006 names back (vhdsl/hanim/names.json).
// Segment names: l_thigh, l_calf, l_talus, l_tarsal_proximal_phalanx_2, l5, skull,
// l_upperarm, l_forearm, l_carpal (the hand); humanoid_root and sacroiliac carry no segment here
// (their bones, sacrum and pelvis, have no single distal end in this tree).
//
// The table gives absolute centres (metres, standing figure, nominal height 1.7504 m =
// skull_tip); each `at` below is the centre minus its parent's centre, and the absolute
// centre is repeated in the comment on the joint's first line. The table is not
// left/right symmetric (e.g. l_hip x 0.0961, r_hip x -0.0950), so both sides are written
// out rather than mirrored. Every rest orientation is the identity (H-Anim: all joint
// frames parallel to the humanoid's at rest; +X left, +Y up, +Z forward).
// Segment lengths and directions point from each joint to its child's centre (or to the
// end-effector site: skull_tip, l_/r_hand_tip, l_/r_forefoot_tip from the same appendix;
// r_forefoot_tip uses y 0.0227, as the 19774 example, where the 1.1 file prints -0.0227).
//
// DOFs: rx, ry, rz on every joint (an H-Anim joint rotation is a free 3-D rotation),
// plus tx, ty, tz on humanoid_root. No limits: H-Anim leaves joint limits to the model
// (llimit/ulimit are empty by default), and this skeleton must accept any LOA-1 motion.
// Sign conventions as in humanoid.vh: rx > 0 carries +Y toward +Z, ry > 0 carries +Z
// toward +X, rz > 0 carries +X toward +Y — here on both sides (no mirroring), so e.g.
// rz > 0 abducts the left hip but adducts the right one.
//
// Tree (H-Anim 1.1 LOA 1): humanoid_root -> sacroiliac -> l_/r_hip -> knee ->
// talocrural -> metatarsophalangeal_2; humanoid_root -> vl5 -> skullbase; vl5 -> l_/r_shoulder ->
// elbow -> radiocarpal.

skeleton HAnimLOA1 {
    profile hanim_loa1

    joint humanoid_root root {           // centre 0 0.824 0.0277
        at (0, 0.824, 0.0277) m
        dof tx, ty, tz, rx, ry, rz
    }

    joint sacroiliac of humanoid_root {  // centre 0 0.9149 0.0016
        at (0, 0.0909, -0.0261) m
        dof rx, ry, rz
    }

    joint l_hip of sacroiliac {          // centre 0.0961 0.9124 -0.0001
        at (0.0961, -0.0025, -0.0017) m
        dof rx, ry, rz
        segment l_thigh {
            length 0.4269 m
            direction (0.018506, -0.997205, 0.072383)
        }
    }

    joint l_knee of l_hip {              // centre 0.104 0.4867 0.0308
        at (0.0079, -0.4257, 0.0309) m
        dof rx, ry, rz
        segment l_calf {
            length 0.4339 m
            direction (0.014059, -0.970519, -0.240613)
        }
    }

    joint l_talocrural of l_knee {       // centre 0.1101 0.0656 -0.0736
        at (0.0061, -0.4211, -0.1044) m
        dof rx, ry, rz
        segment l_talus {
            length 0.1284 m
            direction (-0.011684, -0.510216, 0.859967)
        }
    }

    joint l_metatarsophalangeal_2 of l_talocrural {  // centre 0.1086 0.0001 0.0368
        at (-0.0015, -0.0655, 0.1104) m
        dof rx, ry, rz
        segment l_tarsal_proximal_phalanx_2 {
            length 0.1140 m
            direction (0.235077, 0.013157, 0.971888)
            site l_forefoot_tip at end
        }
    }

    joint r_hip of sacroiliac {          // centre -0.095 0.9171 0.0029
        at (-0.095, 0.0022, 0.0013) m
        dof rx, ry, rz
        segment r_thigh {
            length 0.4269 m
            direction (0.019444, -0.997516, 0.067704)
        }
    }

    joint r_knee of r_hip {              // centre -0.0867 0.4913 0.0318
        at (0.0083, -0.4258, 0.0289) m
        dof rx, ry, rz
        segment r_calf {
            length 0.4339 m
            direction (0.015211, -0.968173, -0.249821)
        }
    }

    joint r_talocrural of r_knee {       // centre -0.0801 0.0712 -0.0766
        at (0.0066, -0.4201, -0.1084) m
        dof rx, ry, rz
        segment r_talus {
            length 0.1339 m
            direction (0.000000, -0.531743, 0.846906)
        }
    }

    joint r_metatarsophalangeal_2 of r_talocrural {  // centre -0.0801 0 0.0368
        at (0, -0.0712, 0.1134) m
        dof rx, ry, rz
        segment r_tarsal_proximal_phalanx_2 {
            length 0.1132 m
            direction (-0.213832, 0.200578, 0.956057)
            site r_forefoot_tip at end
        }
    }

    joint vl5 of humanoid_root {         // centre 0.0028 1.0568 -0.0776
        at (0.0028, 0.2328, -0.1053) m
        dof rx, ry, rz
        segment l5 {
            length 0.5731 m
            direction (0.002792, 0.984282, 0.176581)
        }
    }

    joint skullbase of vl5 {             // centre 0.0044 1.6209 0.0236
        at (0.0016, 0.5641, 0.1012) m
        dof rx, ry, rz
        segment skull {
            length 0.1308 m
            direction (0.004589, 0.990363, -0.138421)
            site skull_tip at end
        }
    }

    joint l_shoulder of vl5 {            // centre 0.2029 1.4376 -0.0387
        at (0.2001, 0.3808, 0.0389) m
        dof rx, ry, rz
        segment l_upperarm {
            length 0.3033 m
            direction (-0.004945, -0.995248, -0.097250)
        }
    }

    joint l_elbow of l_shoulder {        // centre 0.2014 1.1357 -0.0682
        at (-0.0015, -0.3019, -0.0295) m
        dof rx, ry, rz
        segment l_forearm {
            length 0.2696 m
            direction (-0.011128, -0.999264, 0.036721)
        }
    }

    joint l_radiocarpal of l_elbow {     // centre 0.1984 0.8663 -0.0583
        at (-0.003, -0.2694, 0.0099) m
        dof rx, ry, rz
        segment l_carpal {
            length 0.1937 m
            direction (0.049572, -0.997640, 0.047507)
            site l_hand_tip at end
        }
    }

    joint r_shoulder of vl5 {            // centre -0.1907 1.4407 -0.0325
        at (-0.1935, 0.3839, 0.0451) m
        dof rx, ry, rz
        segment r_upperarm {
            length 0.3034 m
            direction (-0.013845, -0.995164, -0.097242)
        }
    }

    joint r_elbow of r_shoulder {        // centre -0.1949 1.1388 -0.062
        at (-0.0042, -0.3019, -0.0295) m
        dof rx, ry, rz
        segment r_forearm {
            length 0.2696 m
            direction (-0.003709, -0.999319, 0.036723)
        }
    }

    joint r_radiocarpal of r_elbow {     // centre -0.1959 0.8694 -0.0521
        at (-0.001, -0.2694, 0.0099) m
        dof rx, ry, rz
        segment r_carpal {
            length 0.1938 m
            direction (-0.005159, -0.998810, 0.048496)
            site r_hand_tip at end
        }
    }
}
