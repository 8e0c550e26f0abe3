"""Targets by name and extension, and :func:`emit_model`, the one entry point the
``vhc compile`` command (and any other caller) uses.

A target is ``vrml97`` (``.wrl``), ``x3d`` (``.x3d``, XML encoding), ``x3dv``
(``.x3dv``, X3D classic VRML encoding of the same HAnimHumanoid), ``gltf`` (``.gltf``,
glTF 2.0 JSON with the buffer embedded), ``glb`` (``.glb``, binary glTF),
``bvh`` (``.bvh``, Biovision Hierarchy motion capture) or ``mjcf`` (MuJoCo XML; no extension implies it, since ``.xml`` could be anything).
Text targets return ``str``, binary ones ``bytes``.
"""

from __future__ import annotations

from vhdsl.bulk import paused_gc
from vhdsl.backends.scene import Options, display_path

EXTENSIONS = {".wrl": "vrml97", ".x3d": "x3d", ".x3dv": "x3dv", ".gltf": "gltf", ".glb": "glb", ".bvh": "bvh"}
TARGETS = ("vrml97", "x3d", "x3dv", "gltf", "glb", "mjcf", "bvh")


class SelectionError(ValueError):
    """The motions or skeleton asked for do not exist or do not fit together."""


def target_for(path: str) -> str | None:
    """The target a file name implies, or None."""
    import os

    return EXTENSIONS.get(os.path.splitext(path)[1].lower())


def select(model, *, motion: str | None = None, all_motions: bool = False, skeleton: str | None = None):
    """(SkeletonIR, [MotionIR]) to write.

    Default: the first motion the file declares (its own motions first, then used
    ones) with its skeleton, or — when there is none — the first skeleton alone.
    ``motion`` picks one motion; ``all_motions`` every motion of the chosen skeleton
    (``skeleton``, else the first motion's skeleton).
    """
    names = list(model.motion_names)
    if motion is not None:
        if motion not in names:
            raise SelectionError(f"no motion `{motion}` in {model.path}; motions: {', '.join(names) or 'none'}")
        ir = model.motion(motion)
        if skeleton is not None and ir.skeleton.name != skeleton:
            raise SelectionError(f"motion `{motion}` drives skeleton `{ir.skeleton.name}`, not `{skeleton}`")
        return ir.skeleton, [ir]
    if skeleton is not None and skeleton not in model.skeleton_names:
        raise SelectionError(f"no skeleton `{skeleton}` in {model.path}; skeletons: {', '.join(model.skeleton_names) or 'none'}")
    if all_motions:
        chosen = skeleton or (model.motion(names[0]).skeleton.name if names else None)
        if chosen is None:
            chosen = model.skeleton_names[0] if model.skeleton_names else None
        if chosen is None:
            raise SelectionError(f"{model.path} declares and uses no skeleton")
        motions = [model.motion(n) for n in names if model.motion(n).skeleton.name == chosen]
        return model.skeleton(chosen), motions
    if skeleton is not None:
        motions = [n for n in names if model.motion(n).skeleton.name == skeleton]
        return model.skeleton(skeleton), [model.motion(motions[0])] if motions else []
    if names:
        ir = model.motion(names[0])
        return ir.skeleton, [ir]
    if not model.skeleton_names:
        raise SelectionError(f"{model.path} declares and uses no skeleton: there is nothing to compile")
    return model.skeleton(), []


@paused_gc()  # the IR and template contexts, built without full collections (vhdsl.bulk)
def emit_model(model, target: str, **options) -> str | bytes:
    """:func:`emit_tree`: every back end walks the joint tree without recursion
    (:mod:`vhdsl.backends.tree`), so any depth the check accepts is written in the
    caller's thread."""
    return emit_tree(model, target, **options)


def emit_tree(model, target: str, *, motion=None, all_motions=False, skeleton=None, fps=None, bone="seed", x3d_version=None, check_names=True, warnings: list | None = None, animation: str = "interpolators", unit: str = "cm", vrml_hanim: bool = False) -> str | bytes:
    """The text (or, for glTF, bytes) of ``model`` compiled to ``target``. Warnings and
    notes a back end has (MJCF: VH720; X3D 3.3: VH740; BVH: VH701, VH702) are appended to ``warnings`` when
    it is a list. ``unit`` is the length unit of a BVH output (cm, mm, m or in);
    ``vrml_hanim`` writes the vrml97 target as an H-Anim 1.1 figure. Raises :class:`SelectionError`, or
    :class:`vhdsl.diagnostics.CompileError` when a name cannot be written."""
    from vhdsl.backends import names

    if target not in TARGETS:
        raise SelectionError(f"target must be one of {', '.join(TARGETS)}, not {target!r}")
    sk, motions = select(model, motion=motion, all_motions=all_motions, skeleton=skeleton)
    if target == "bvh":
        from vhdsl.backends import bvh

        return bvh.emit(sk, motions[:1], fps=fps, report=warnings.append if warnings is not None else None, unit=unit)
    if check_names and target not in ("gltf", "glb", "mjcf"):  # names there are free text
        problems = names.check_names(sk, motions, prefixed=(target in ("x3d", "x3dv") or vrml_hanim))
        if problems:
            from vhdsl.diagnostics import CompileError

            raise CompileError(problems, model.sources)
    options = Options(bone=bone, fps=fps, animation=animation)
    if vrml_hanim and target != "vrml97":
        raise SelectionError("--vrml-hanim writes the VRML97 target (.wrl) as an H-Anim 1.1 figure: it applies to that target only (X3D output is H-Anim already)")
    if animation != "interpolators" and target not in ("x3d", "x3dv"):
        raise SelectionError(f"--animation {animation} writes HAnimMotion, an X3D 4.0 node: it applies to the x3d and x3dv targets only")
    source = display_path(model.path)
    title = f"{motions[0].name} ({sk.name})" if len(motions) == 1 else sk.name
    common = dict(source=source, title=title, sources=model.sources, options=options)
    if target == "mjcf":
        from vhdsl.backends import mjcf

        return mjcf.emit(sk, motions, warnings=warnings, **common)
    if target in ("gltf", "glb"):
        from vhdsl.backends import gltf

        return (gltf.emit if target == "gltf" else gltf.emit_binary)(sk, motions, **common)
    if target == "vrml97":
        from vhdsl.backends import vrml97

        return (vrml97.emit_hanim if vrml_hanim else vrml97.emit)(sk, motions, **common)
    from vhdsl.backends import x3d

    version = x3d_version or x3d.DEFAULT_VERSION
    if animation == "hanim-motion" and version != "4.0":
        raise SelectionError("--animation hanim-motion writes HAnimMotion, an X3D 4.0 node: it needs --x3d-version 4.0 (the default)")
    if target == "x3dv":
        return x3d.emit_classic(sk, motions, version=version, notes=warnings, **common)
    return x3d.emit(sk, motions, version=version, notes=warnings, **common)


__all__ = ["EXTENSIONS", "SelectionError", "TARGETS", "emit_model", "select", "target_for"]
