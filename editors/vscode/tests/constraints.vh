// SYNTAX TEST "source.vh" "a derived motion with constraints"

motion edited of Humanoid {
  from walk
//^^^^ keyword.other.from.vh
  plant l_talocrural from 0 % to 40 % weight 2
//^^^^^ keyword.other.plant.vh
//                   ^^^^ keyword.other.from.vh
//                            ^^ keyword.other.to.vh
//                                    ^^^^^^ keyword.other.weight.vh
  pin r_talocrural at (0.1, 0, 0.2) m from 1 s to 2 s moving chain r_hip to r_talocrural
//^^^ keyword.other.pin.vh
//                                                    ^^^^^^ keyword.other.moving.vh
//                                                           ^^^^^ keyword.other.chain.vh
  reach l_hand_tip to r_shoulder + (0, 0.1, 0.3) m at 0.5 s moving body except root translation
//^^^^^ keyword.other.reach.vh
//                                                          ^^^^^^ keyword.other.moving.vh
//                                                                 ^^^^ keyword.other.body.vh
//                                                                      ^^^^^^ keyword.other.except.vh
//                                                                                  ^^^^^^^^^^^ keyword.other.translation.vh
  floor l_forefoot_tip, r_forefoot_tip
//^^^^^ keyword.other.floor.vh
}
