"""The lint rules of `vhc lint`, one module per rule, grouped by code range:

* ``anthropometry/`` (VH2xx) — segment lengths, symmetry, ranges of motion, mass
  distribution, against the tables in :mod:`vhdsl.anthropometry`;
* ``kinematics/`` (VH3xx) — the joint tree: offsets, profiles, H-Anim names;
* ``motion/`` (VH42x and up) — motion-level checks beyond the semantic stage's VH40x;
* ``style/`` (VH5xx) — declarations that do nothing.

The framework: :mod:`.base` (Rule, registry, Context), :mod:`.config` (pyproject /
vhc.toml), :mod:`.suppress` (``// vhc: allow``), :mod:`.runner` (files, folders,
``-j``), :mod:`.docs` (``docs/rules.md``). The codes of the parser and the semantic
stage (VH0xx, VH1xx, VH40x, VH9xx) are reported by ``vhc lint`` too, since it runs the
full check first; they are documented in :mod:`vhdsl.diagnostics.explanations`.
"""

#: Every rule module, in code order; :func:`vhdsl.rules.base.all_rules` imports them.
RULE_MODULES = [
    "anthropometry.unknown_table",
    "anthropometry.segment_length",
    "anthropometry.range_of_motion",
    "anthropometry.symmetry",
    "anthropometry.parallel_axis",
    "anthropometry.com_height",
    "anthropometry.stature",
    "kinematics.offset_length",
    "kinematics.profile",
    "kinematics.hanim_names",
    "motion.angular_speed",
    "motion.limits_between_keys",
    "style.unused_segment",
    "style.unused_site",
]
