// walk_retargeted.vh — the walk of walk.vh edited by constraints, for a figure of any
// height (`vhc compile examples/walk_retargeted.vh --param height=1.5m -o small.x3d`).
//
// Shows: a derived motion (`from walk`: the keys, duration, loop and interpolation of
// another module's motion), `floor` constraints that keep the toes out of the floor,
// each solved by its own leg (`moving chain`), and a `reach` relative to a joint with
// an offset in body heights (H), so that it scales with the figure.
//
// The keys of walk.vh were solved for the default 1.75 m figure, and even there the
// tips of the toes dip up to 1.5 cm into the floor while they are extended; at 1.5 m
// they dip 1.6 cm. The `floor` constraints lift them out, at every frame of the cycle,
// by bending each leg's own hip, knee, ankle and toes a little (the solver spreads the
// change over the cycle with a hierarchical B-spline, so the loop stays seamless). The
// left hand, meanwhile, comes up to wave beside the head for a fifth of the cycle.

use humanoid
use "walk.vh"

motion walk_retargeted of Humanoid {
    from walk

    floor l_forefoot_tip moving chain l_hip to l_midtarsal
    floor r_forefoot_tip moving chain r_hip to r_midtarsal
    reach l_hand_tip to skullbase + (0.12 H, 0.08 H, 0.04 H) from 40 % to 60 % moving chain l_shoulder to l_radiocarpal
}
