/* Every construct of the language, once: the golden AST test parses this file and
   compares the result with constructs.ast.json. */
use humanoid
use body.arms
use "./limbs.vh";

skeleton Arm(height = 1.75 m, body_mass = 70 kg, reach = 0.4 * height + 2 cm) {
  table seed
  profile hanim_loa1
  // The root: a vector offset, a rest orientation, six DOFs.
  joint l_clavicle root {
    at (0.1, 1.4, 0) m
    orient (0, 0, 1) 90 deg
    dof tx, ty [-1 cm, 1 cm], tz, rx [-10 deg, 10 deg], ry, rz
    segment l_collar {
      length 0.12 H
      direction (1, 0, 0)
      mass 0.005 BM
      com 0.5
      gyration 0.3
      site l_collar_tip at end
    }
  }
  joint l_shoulder of l_clavicle {
    original "mixamorig:LeftArm"
    at end of l_collar
    dof rx [-180 deg, 60 deg], ry [-90 deg, 90 deg], rz [-0.5 rad, 3.1 rad]
    segment l_upperarm {
      length 0.202 * height
      mass 2 kg
      com 0.5506
      gyration 0.542 about proximal
      site l_deltoid at (0.02, -0.05, 0) m original "Left \"Deltoid\" \\ mark";
      original "Left Upper Arm"
    }
  }
  joint l_elbow of l_shoulder {
    at end
    dof rx [-150 deg, 0 deg]
    segment l_forearm { length 0.151 H; gyration 0.3 about distal; site l_wrist_site at (0 m, -(0.151 * height), 1 mm) }
  }
  joint l_tool of l_elbow {
    dh a 5 cm, alpha 90 deg, d -(1 cm), theta 0 rad
    dof rz
  }
  mirror l_clavicle
}

motion reach of Arm {
  duration 3.333 s
  loop
  interpolate bspline
  key 0 % { l_shoulder.rx = 0 deg }
  key 0.39 cycle { l_shoulder.rx = -60 deg; l_elbow.rx = -30 deg, }
  key 2500 ms { l_clavicle.ty = +0.5 cm, l_shoulder.rz = 10 deg / 2 }
}

// The motion algebra: every form of `from EXPR`.
motion composed of Arm {
  from reach then mirror captured speed 80 % crossfade 0.3 s carry position
    then reverse (reach repeat 2 stride (0, 0, 1) m carry none) trim 10 % to 2 s offset 0.2 s
    then blend(reach 30 %, captured { 0 s = 1, 1 s = 0, }, reach)
    then layer(reach, captured weight 50 % relative rest) then layer(reach, captured relative first)
    then mask(reach, captured on l_elbow, reach on l_shoulder,)
    then (reach then captured carry all);
}

motion edited of Arm {
  from reach
  plant l_wrist_site from 0 % to 40 % weight 2
  pin l_elbow at (0.1, 1.2, 0.2) m from 1 s to 2 s moving chain l_clavicle to l_elbow moving root translation
  reach l_wrist_site to l_clavicle + (0, -0.1, 30 cm) at 0.5 s orient (0, 1, 0) 90 deg moving body except root translation
  reach l_wrist_site to l_tool from 0.2 s to 0.3 s;
  floor l_wrist_site, l_elbow
  floor l_tool from 0 s to 1 s moving body weight 0.5
}

motion edited_composition of Arm {
  from mirror reach then retarget(captured, l_elbow = l_elbow) crossfade 0.2 s
  rate 60 Hz
  pin l_wrist_site at l_elbow + (0, -25 cm, 0) from 10 % to 20 %
}

motion captured of Arm {
  once
  interpolate step
  rate 120 Hz
  channels l_shoulder.rx deg, l_elbow.rx rad,
  frames {|
    -10.0  -0.5
    -11.5  -0.52
  |}
}

