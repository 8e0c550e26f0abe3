// SYNTAX TEST "source.vh" "expressions: numbers, every unit, operators, parentheses, names"

skeleton units(
  a = 1 m, b = 2 cm, c = 3 mm, h = 0.5 H,
//    ^ constant.numeric.decimal.vh
//      ^ keyword.other.unit.length.vh
//               ^^ keyword.other.unit.length.vh
//                         ^^ keyword.other.unit.length.vh
//                                     ^ keyword.other.unit.length.vh
  i1 = 3 in,
//       ^^ keyword.other.unit.length.vh
  e = 90 deg, f = 1.5 rad,
//       ^^^ keyword.other.unit.angle.vh
//                    ^^^ keyword.other.unit.angle.vh
  g = 1 s, k = 250 ms, l = 50 %, n = 0.5 cycle,
//      ^ keyword.other.unit.time.vh
//                 ^^ keyword.other.unit.time.vh
//                            ^ keyword.other.unit.time.vh
//                                       ^^^^^ keyword.other.unit.time.vh
  o = 70 kg, p = 0.1 BM, q = 120 Hz,
//       ^^ keyword.other.unit.mass.vh
//                   ^^ keyword.other.unit.mass.vh
//                               ^^ keyword.other.unit.frequency.vh
  r = 42, t = 3.25, u = .5, v = 2., w = 1e3, x = 6.02E+23, y = 1.5e-3 m,
//    ^^ constant.numeric.decimal.vh
//            ^^^^ constant.numeric.decimal.vh
//                      ^^ constant.numeric.decimal.vh
//                              ^^ constant.numeric.decimal.vh
//                                      ^^^ constant.numeric.decimal.vh
//                                               ^^^^^^^^ constant.numeric.decimal.vh
//                                                             ^^^^^^ constant.numeric.decimal.vh
//                                                                    ^ keyword.other.unit.length.vh
  z = 80deg, z2 = 1.5m, z3 = 45%,
//    ^^ constant.numeric.decimal.vh
//      ^^^ keyword.other.unit.angle.vh
//                   ^ keyword.other.unit.length.vh
//                             ^ keyword.other.unit.time.vh
  sum = a + b - c, prod = a * 2 / 3, neg = -a, pos = +a, nest = -(a + (b - c)) * 2,
//^^^ variable.parameter.vh
//      ^ variable.other.vh
//        ^ keyword.operator.arithmetic.vh
//            ^ keyword.operator.arithmetic.vh
//                          ^ keyword.operator.arithmetic.vh
//                              ^ keyword.operator.arithmetic.vh
//                                                              ^ keyword.operator.arithmetic.vh
//                                                               ^ punctuation.section.parens.begin.vh
//                                                                          ^ punctuation.section.parens.end.vh
  mass_like = 2 * m2, hzz = 1 * Hz_ref, s_1 = deg_x
//                ^^ variable.other.vh
//                              ^^^^^^ variable.other.vh
//                                      ^^^ variable.parameter.vh
//                                            ^^^^^ variable.other.vh
) {}

skeleton vectors {
  joint humanoid_root root {
    at (0 m, 90 cm, -0.5 mm)
//              ^^ keyword.other.unit.length.vh
//                       ^^ keyword.other.unit.length.vh
    segment torso { direction (0.6, -0.8, 0) }
//                             ^^^ constant.numeric.decimal.vh
//                                  ^ keyword.operator.arithmetic.vh - constant.numeric.decimal.vh
//                                   ^^^ constant.numeric.decimal.vh
    orient (0, 1, 0) -0.5 * 3.14 rad
//                          ^^^^ constant.numeric.decimal.vh
//                               ^^^ keyword.other.unit.angle.vh
  }
}
