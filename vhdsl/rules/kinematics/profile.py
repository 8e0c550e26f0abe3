"""VH302 kinematics.profile."""

from __future__ import annotations

from vhdsl.diagnostics.model import Label, Severity
from vhdsl.rules.base import Rule


class Profile(Rule):
    """A skeleton does not have the joints or DOFs its declared profile requires.

    ## What it does
    `profile NAME` claims that the skeleton follows an articulation profile. The rule
    checks the claim against `vhdsl/anthropometry/data/profiles.json`:
    - `seed` — the seed paper's skeleton, 17 joints with 37 DOFs;
    - `hanim_loa1` — H-Anim Level of Articulation 1: exactly its 18 joints
      (humanoid_root, sacroiliac, vl5, skullbase and, per side, hip, knee,
      talocrural, metatarsophalangeal_2, shoulder, elbow, radiocarpal; 1.1 names
      such as `l_ankle` and `l_midtarsal` are accepted);
    - `hanim_loa0` — the humanoid_root alone.
    It reports an unknown profile, a wrong joint or DOF count, a missing joint and a
    joint the profile does not have.

    ## Why
    Content built for a profile (H-Anim LOA-1 animations, the seed's 37-value pose
    vectors) only works on skeletons that really have that articulation.

    ## Example
    ```vh
    skeleton Seedish {
        profile seed
        joint pelvis root { dof tx, ty, tz, rx, ry, rz }
    }
    ```

    ## Fix
    Add or rename the joints the message names, or drop the `profile` claim.
    """

    code = "VH302"
    name = "kinematics.profile"
    severity = Severity.ERROR
    summary = "a skeleton whose joints or DOFs do not match its declared `profile`"

    def check(self, ctx):
        from vhdsl.anthropometry import profiles
        from vhdsl.diagnostics.suggest import did_you_mean

        known = profiles()["profiles"]
        for skeleton in ctx.skeletons():
            if skeleton.profile is None:
                continue
            span = skeleton.profile_span
            profile = known.get(skeleton.profile)
            if profile is None:
                yield self.diagnostic(
                    f"unknown profile `{skeleton.profile}`",
                    span,
                    help=did_you_mean(skeleton.profile, known) or "known profiles: " + ", ".join(known),
                )
                continue
            joints = skeleton.joints
            dofs = sum(len(j.dofs) for j in joints)
            spec = profile.get("joints")
            if isinstance(spec, int) and len(joints) != spec:
                yield self.diagnostic(
                    f"profile `{skeleton.profile}` has {spec} joints; `{skeleton.name}` has {len(joints)}",
                    span,
                    help=f"the {profile['title']} has {spec} joints",
                )
            if "dofs" in profile and dofs != profile["dofs"]:
                yield self.diagnostic(
                    f"profile `{skeleton.profile}` has {profile['dofs']} DOFs; `{skeleton.name}` has {dofs}",
                    span,
                    help=f"the {profile['title']} has {profile['dofs']} DOFs",
                )
            if isinstance(spec, list):
                names = {j.name: j for j in joints}
                accepted = {n for slot in spec for n in slot}
                missing = [slot[0] for slot in spec if not any(n in names for n in slot)]
                if missing:
                    yield self.diagnostic(
                        f"`{skeleton.name}` claims profile `{skeleton.profile}` but has no "
                        + ", ".join(f"`{n}`" for n in missing),
                        span,
                        help=f"the {profile['title']} needs these joints",
                    )
                for joint in joints:
                    if joint.name not in accepted and joint.mirror_of is None:
                        yield self.diagnostic(
                            f"`{joint.name}` is not a joint of profile `{skeleton.profile}`",
                            joint.name_span,
                            labels=[Label(span, "profile claimed here")],
                            help=did_you_mean(joint.name, accepted) or f"the {profile['title']} has no such joint",
                        )
