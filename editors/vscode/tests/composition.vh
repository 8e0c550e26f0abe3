// SYNTAX TEST "source.vh" "the motion algebra: from, then, repeat, speed, trim, offset, reverse, mirror, blend, layer, mask, retarget"

motion stroll of walker {
  from walk repeat 4 stride (0, 0, 1.3) m carry none
//^^^^ keyword.other.from.vh
//          ^^^^^^ keyword.other.repeat.vh
//                   ^^^^^^ keyword.other.stride.vh
//                                        ^^^^^ keyword.other.carry.vh
//                                              ^^^^ constant.language.carry.vh
    then wave speed 80 % crossfade 0.4 s carry position
//  ^^^^ keyword.other.then.vh
//            ^^^^^ keyword.other.speed.vh
//                       ^^^^^^^^^ keyword.other.crossfade.vh
//                                             ^^^^^^^^ constant.language.carry.vh
    then reverse wave trim 10 % to 0.5 s offset 0.2 s carry all
//       ^^^^^^^ keyword.other.reverse.vh
//                    ^^^^ keyword.other.trim.vh
//                              ^^ keyword.other.to.vh
//                                       ^^^^^^ keyword.other.offset.vh
//                                                          ^^^ constant.language.carry.vh
    then mirror reach
//       ^^^^^^ keyword.other.mirror.vh
}

motion mixed of walker {
  from blend(walk 70 %, run { 0 s = 0, 2 s = 1 })
//     ^^^^^ keyword.other.blend.vh
//                                ^ keyword.operator.assignment.vh
    then layer(stand, breathe weight 50 % relative rest)
//       ^^^^^ keyword.other.layer.vh
//                            ^^^^^^ keyword.other.weight.vh
//                                        ^^^^^^^^ keyword.other.relative.vh
//                                                 ^^^^ constant.language.layer-reference.vh
    then layer(stand, breathe relative first)
//                                     ^^^^^ constant.language.layer-reference.vh
    then mask(walk, wave on vl5)
//       ^^^^ keyword.other.mask.vh
//                       ^^ keyword.other.on.vh
//                          ^^^ variable.other.joint.vh
    then retarget(other_walk, l_toe = l_midtarsal)
//       ^^^^^^^^ keyword.other.retarget.vh
}
