// SYNTAX TEST "source.vh" "segments and sites: length, direction, mass, com, gyration about, site"

skeleton leg_demo(height = 1.8 m, body_mass = 75 kg) {
  joint l_hip root {
    segment l_thigh {
//  ^^^^^^^ keyword.declaration.segment.vh
//          ^^^^^^^ entity.name.class.segment.vh
//                  ^ punctuation.section.block.begin.vh
      length 0.245 H
//    ^^^^^^ keyword.other.length.vh
//           ^^^^^ constant.numeric.decimal.vh
//                 ^ keyword.other.unit.length.vh
      direction (0, -1, 0);
//    ^^^^^^^^^ keyword.other.direction.vh
//              ^ punctuation.section.parens.begin.vh
//                  ^ keyword.operator.arithmetic.vh
//                       ^ punctuation.section.parens.end.vh
      mass 0.1 BM
//    ^^^^ keyword.other.mass.vh
//         ^^^ constant.numeric.decimal.vh
//             ^^ keyword.other.unit.mass.vh
      com 0.433
//    ^^^ keyword.other.com.vh
//        ^^^^^ constant.numeric.decimal.vh
      gyration 0.323
//    ^^^^^^^^ keyword.other.gyration.vh
      gyration 0.540 about proximal
//    ^^^^^^^^ keyword.other.gyration.vh
//             ^^^^^ constant.numeric.decimal.vh
//                   ^^^^^ keyword.other.about.vh
//                         ^^^^^^^^ constant.language.gyration-reference.vh
      gyration 0.653 about distal;
//                         ^^^^^^ constant.language.gyration-reference.vh
      gyration 0.323 about com
//                   ^^^^^ keyword.other.about.vh
//                         ^^^ constant.language.gyration-reference.vh
      site l_knee_crease at (0, -0.4, 0.05) m
//    ^^^^ keyword.declaration.site.vh
//         ^^^^^^^^^^^^^ entity.name.label.site.vh
//                       ^^ keyword.other.at.vh
//                                    ^^^^ constant.numeric.decimal.vh
//                                        ^ punctuation.section.parens.end.vh
//                                          ^ keyword.other.unit.length.vh
      site l_knee_tip at end
//    ^^^^ keyword.declaration.site.vh
//         ^^^^^^^^^^ entity.name.label.site.vh
//                       ^^^ keyword.other.end.vh
      site l_mid at end of l_thigh;
//         ^^^^^ entity.name.label.site.vh
//                      ^^ keyword.other.of.vh
//                         ^^^^^^^ variable.other.segment.vh
      site l_toe at (0, -1, 0) cm original "Left Toe"
//                                ^^^^^^^^ keyword.other.original.vh
//                                         ^^^^^^^^^^ string.quoted.double.vh
      original "mixamorig:LeftUpLeg"
//    ^^^^^^^^ keyword.other.original.vh
//             ^^^^^^^^^^^^^^^^^^^^^ string.quoted.double.vh
    }
    segment l_shank { length height * 0.246; mass 3.5 kg; }
//  ^^^^^^^ keyword.declaration.segment.vh
//          ^^^^^^^ entity.name.class.segment.vh
//                    ^^^^^^ keyword.other.length.vh
//                           ^^^^^^ variable.other.vh
//                                  ^ keyword.operator.arithmetic.vh
//                                         ^ punctuation.terminator.statement.vh
//                                           ^^^^ keyword.other.mass.vh
//                                                    ^^ keyword.other.unit.mass.vh
  }
}
