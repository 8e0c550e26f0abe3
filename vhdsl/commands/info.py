"""`vhc info FILE`: what a file's skeletons and motions are made of.

For each skeleton: its joints (parent, rest offset), DOFs with their limits (degrees
for rotations, metres for translations), segments (length, mass, centre of mass),
sites, the total mass and the rest-pose COM height as a fraction of the height (the
seed says 5/9); then the motions. ``--format json`` gives the same as data.
"""

from __future__ import annotations

import math
import sys

from vhdsl.cli import EXIT_OK, UsageError, import_arguments, import_options, load_model, param_argument, parse_params

SEED_COM_FRACTION = 5.0 / 9.0


def register(sub) -> None:
    info = sub.add_parser(
        "info",
        help="describe a file's skeletons (joints, DOFs, segments, COM) and motions",
        description="Print the joints, DOFs with limits, segments and mass properties of each skeleton, and the motions.",
    )
    info.add_argument("file", metavar="FILE")
    info.add_argument("--skeleton", metavar="S", help="describe only this skeleton")
    param_argument(info)
    info.add_argument("--format", choices=["text", "json"], default="text", help="output format (default: text)")
    import_arguments(info)
    info.set_defaults(handler=run)


def run(args) -> int:
    params = parse_params(args.param)
    model, status = load_model(args.file, params, import_options=import_options(args))
    if model is None:
        return status
    program = model.program
    if args.skeleton is not None:
        if args.skeleton not in model.skeleton_names:
            raise UsageError(f"no skeleton `{args.skeleton}` in {model.path}; skeletons: {', '.join(model.skeleton_names) or 'none'}")
        names = [args.skeleton]
    else:
        # The file's own skeletons; a file that only uses one (walk.vh) shows that one.
        names = list(program.local_skeletons) or model.skeleton_names[:1]
    described = [describe_skeleton(model.skeleton(n)) for n in names]
    motions = [describe_motion(model.motion(n)) for n in program.local_motions]
    if args.format == "json":
        import json

        json.dump({"skeletons": described, "motions": motions}, sys.stdout, indent=1, allow_nan=False)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(render_text(described, motions))
    return EXIT_OK


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def describe_skeleton(sk) -> dict:
    """A JSON-ready description: limits in degrees (rotations) or metres, ∞ as null."""
    joints = []
    for joint in sk.joints:
        dofs = []
        for d in joint.dofs:
            dof = sk.dofs[d]
            scale = 180.0 / math.pi if dof.kind == "rotation" else 1.0
            lo, hi = dof.limits
            dofs.append(
                {
                    "name": dof.name.split(".", 1)[1],
                    "kind": dof.kind,
                    "axis": dof.axis.tolist(),
                    "limits": [_finite(lo * scale), _finite(hi * scale)],
                    "unit": "deg" if dof.kind == "rotation" else "m",
                }
            )
        joints.append(
            {
                "name": joint.name,
                "parent": sk.joints[joint.parent].name if joint.parent >= 0 else None,
                "offset": joint.offset.tolist(),
                "placement": joint.placement,
                "mirror_of": joint.mirror_of,
                "dofs": dofs,
            }
        )
    segments = [
        {
            "name": s.name,
            "joint": s.joint_name,
            "length": s.length,
            "mass": s.mass,
            "com": s.com_fraction,
            "inertia": s.inertia.tolist(),
            "assumed": list(s.mass_properties.assumed),
        }
        for s in sk.segments
    ]
    sites = [{"name": s.name, "segment": s.segment, "offset": s.offset.tolist()} for s in sk.sites]
    fraction = sk.rest_com_height_fraction() if sk.total_mass > 0 else math.nan
    return {
        "name": sk.name,
        "params": dict(sk.params),
        "joints": joints,
        "dof_count": len(sk.dofs),
        "segments": segments,
        "sites": sites,
        "total_mass": sk.total_mass,
        "height": sk.height,
        "com_height_fraction": _finite(fraction),
    }


def describe_motion(motion) -> dict:
    return {
        "name": motion.name,
        "skeleton": motion.skeleton_name,
        "duration": motion.duration,
        "loop": motion.loop,
        "interpolation": motion.interpolation,
        "keys": len(motion.keys) if motion.keys is not None else None,
        "rate": motion.rate,
        "frames": len(motion.key_times()) if motion.keys is None else None,
        "dofs": sorted({motion.skeleton.dof_names[d] for t in motion.tracks for d in t.dofs.tolist()} | {motion.skeleton.dof_names[d] for j in motion.slerp_joints for d in j.dofs.tolist()}),
        # A composed motion (`from ...`): its outermost operation and the written motions it is made of.
        "composed": {"operation": motion.operation, "from": [leaf.name for leaf in motion.leaves()]} if hasattr(motion, "leaves") else None,
    }


def _number(value: float | None) -> str:
    return "∞" if value is None else f"{value:g}"


def _param(name: str, value: float) -> str:
    unit = " m" if name == "height" else " kg" if name == "body_mass" else ""
    return f"{name} = {value:g}{unit}"


def render_text(skeletons: list[dict], motions: list[dict]) -> str:
    out: list[str] = []
    for sk in skeletons:
        out.append(f"skeleton {sk['name']}: {len(sk['joints'])} joints, {sk['dof_count']} DOFs, {len(sk['segments'])} segments, {len(sk['sites'])} sites")
        if sk["params"]:
            out.append("  parameters: " + ", ".join(_param(k, v) for k, v in sk["params"].items()))
        out.append("")
        width = max([len(j["name"]) for j in sk["joints"]] + [5])
        out.append(f"  {'joint':<{width}}  {'parent':<{width}}  DOFs (rotation limits in deg, translation limits in m)")
        for j in sk["joints"]:
            dofs = []
            for d in j["dofs"]:
                lo, hi = d["limits"]
                dofs.append(d["name"] if lo is None and hi is None else f"{d['name']} [{_number(lo)}, {_number(hi)}]")
            out.append(f"  {j['name']:<{width}}  {j['parent'] or '-':<{width}}  {', '.join(dofs) or '(fixed)'}")
        if sk["segments"]:
            out.append("")
            sw = max([len(s["name"]) for s in sk["segments"]] + [7])
            out.append(f"  {'segment':<{sw}}  {'joint':<{width}}  {'length m':>9}  {'mass kg':>8}  {'com':>6}")
            for s in sk["segments"]:
                mass = f"{s['mass']:8.3f}" if "mass" not in s["assumed"] else f"{'-':>8}"
                com = f"{s['com']:6.3f}" if "com" not in s["assumed"] else f"{'-':>6}"
                out.append(f"  {s['name']:<{sw}}  {s['joint']:<{width}}  {s['length']:9.4f}  {mass}  {com}")
        if sk["sites"]:
            out.append("")
            out.append("  sites: " + ", ".join(s["name"] for s in sk["sites"]))
        out.append("")
        out.append(f"  total mass {sk['total_mass']:g} kg, height {sk['height']:.4g} m")
        fraction = sk["com_height_fraction"]
        if fraction is None:
            out.append("  COM height: no segment has a mass")
        else:
            out.append(f"  COM height (rest pose) {fraction:.4f} of the height (the seed: 5/9 = {SEED_COM_FRACTION:.4f})")
        out.append("")
    if motions:
        out.append("motions")
        for m in motions:
            if m.get("composed"):
                count = f"a {m['composed']['operation']} of {', '.join(m['composed']['from'])}, {m['frames']} key times"
            elif m["keys"] is not None:
                count = f"{m['keys']} keys"
            else:
                count = f"{m['frames']} frames at {m['rate']:g} Hz"
            mode = "loop" if m["loop"] else "once"
            out.append(f"  {m['name']} of {m['skeleton']}: {m['duration']:g} s, {mode}, {m['interpolation']}, {count}, {len(m['dofs'])} DOFs animated")
        out.append("")
    return "\n".join(out)
