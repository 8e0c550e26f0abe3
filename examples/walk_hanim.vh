// walk_hanim.vh — the walk of walk.vh, walking forward with its feet planted, moved onto
// another skeleton: the H-Anim LOA-1 figure of stdlib/hanim_loa1.vh (other proportions,
// other DOF orders, another name for the foot joint).
//
// Shows: a composed motion constrained (`walk repeat 2 stride ...` is the source the
// `plant`s edit: the in-place walk's stance feet slide about 5 cm a step at this stride;
// planted, they stay put), and `retarget(M, TARGET = SOURCE, ...)`, which moves a motion
// onto the skeleton the motion is `of`: joints of one name correspond, the pairs map the
// others (LOA-1's toe joint is `l_metatarsophalangeal_2`, the Humanoid's `l_midtarsal`),
// rotations are carried over as rotations, the root's translation is scaled by the
// ratio of the pelvis heights, and the plants are solved again on the LOA-1 figure.

use humanoid
use hanim_loa1
use "walk.vh"

// Two cycles walking forward: each ankle stays where it touched down while its foot
// carries the body, and at the end the tip of the left foot stays while its heel rises
// (the walk's keys drag it back 18 cm there, where the next cycle would lift it).
motion stroll_planted of Humanoid {
    from walk repeat 2 stride (0, 0, 1.1) m

    plant r_talocrural from 0.1 s to 0.45 s
    plant l_talocrural from 0.65 s to 1 s
    plant r_talocrural from 1.2 s to 1.55 s
    plant l_talocrural from 1.75 s to 2.1 s
    plant l_forefoot_tip from 2.1 s to 2.2 s
}

// The ankles are planted on the LOA-1 figure too. Its feet are longer and flatter than
// the Humanoid's, so the tip of the left foot, turned by the walk's ankle keys about the
// planted ankle, rolls 16 cm over the floor in the first stance: allowed here (plant the
// tip as well to keep it, at the cost of a stiffer foot).
// vhc: allow VH471 the foot rolls about its planted ankle
motion stroll_loa1 of HAnimLOA1 {
    from retarget(stroll_planted, l_metatarsophalangeal_2 = l_midtarsal, r_metatarsophalangeal_2 = r_midtarsal)
}
