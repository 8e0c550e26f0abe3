"""The X3D joint tree written in Python (vhdsl.backends.x3d_tree) and the joint data
computed for all joints at once (limit_texts, numbers.shortest_rows, VRML97's rest
transforms): each against what it replaced — the template loop, joint_limits,
numbers.shortest, Format.exact_vec / exact_rotation — on the repository's files,
random skeletons and hostile strings."""

from __future__ import annotations

import dataclasses
import random
from pathlib import Path

import numpy as np
import pytest
from markupsafe import Markup

from tests.conftest import ROOT
from vhdsl.backends import numbers, x3d
from vhdsl.backends.scene import Format
from vhdsl.backends.templating import environment
from vhdsl.backends.x3d_tree import joint_tree
from vhdsl.ir.model import Model
from vhdsl.semantic import analyze_file

#: The loop x3d.x3d.j2 had before x3d_tree (session 7), with its metadata macro.
TEMPLATE_LOOP = """{% macro metadata(pad, vh_name, original) -%}
{# One metadata node per X3D node (the field is an SFNode): two strings go in a set. #}
{% if vh_name and original is not none -%}
{{ pad }}<MetadataSet containerField='metadata' name='vhdsl'>
{{ pad }}  <MetadataString containerField='value' name='{{ metadata_name }}' value='{{ [vh_name] | mfstring | attr }}'/>
{{ pad }}  <MetadataString containerField='value' name='original' value='{{ [original] | mfstring | attr }}'/>
{{ pad }}</MetadataSet>
{%- elif vh_name -%}
{{ pad }}<MetadataString containerField='metadata' name='{{ metadata_name }}' value='{{ [vh_name] | mfstring | attr }}'/>
{%- else -%}
{{ pad }}<MetadataString containerField='metadata' name='original' value='{{ [original] | mfstring | attr }}'/>
{%- endif %}
{%- endmacro %}
{% for j in nodes %}
{% if j.close %}
{{ j.pad }}</HAnimJoint>
{% else %}
{{ j.pad }}<!-- joint {{ j.name }}, from {{ j.where | xmlcomment }} -->
{{ j.pad }}<HAnimJoint {% if j.container %}containerField='{{ j.container }}' {% endif %}DEF='{{ j.def }}'{% if j.field_name %} name='{{ j.field_name }}'{% endif %} center='{{ j.center }}'{% if j.limits %} llimit='{{ j.limits.lower }}' ulimit='{{ j.limits.upper }}'{% if j.limits.orientation %} limitOrientation='{{ j.limits.orientation }}'{% endif %}{% endif %}>
{% if j.metadata or j.original is not none %}
{{ metadata(j.pad + "  ", j.metadata, j.original) }}
{% endif %}
{% for s in j.segments %}
{{ j.pad }}  <!-- segment {{ s.name }}, from {{ s.where | xmlcomment }} -->
{{ j.pad }}  <HAnimSegment DEF='{{ s.def }}'{% if s.field_name %} name='{{ s.field_name }}'{% endif %}{% if s.mass %} mass='{{ s.mass }}' centerOfMass='{{ s.com }}' momentsOfInertia='{{ s.inertia }}'{% endif %}>
{% if s.metadata or s.original is not none %}
{{ metadata(j.pad + "    ", s.metadata, s.original) }}
{% endif %}
{% if s.bone %}
{{ j.pad }}    <Transform translation='{{ s.translation }}' rotation='{{ s.rotation }}' scale='{{ s.scale }}'>
{{ j.pad }}      <Shape USE='{{ bone.def }}'/>
{{ j.pad }}    </Transform>
{% endif %}
{% for site in s.sites %}
{{ j.pad }}    <!-- site {{ site.name }}, from {{ site.where | xmlcomment }} -->
{% if site.original is not none %}
{{ j.pad }}    <HAnimSite DEF='{{ site.def }}' name='{{ site.name }}' translation='{{ site.translation }}'>
{{ metadata(j.pad + "      ", None, site.original) }}
{{ j.pad }}    </HAnimSite>
{% else %}
{{ j.pad }}    <HAnimSite DEF='{{ site.def }}' name='{{ site.name }}' translation='{{ site.translation }}'/>
{% endif %}
{% endfor %}
{{ j.pad }}  </HAnimSegment>
{% endfor %}
{% endif %}
{% endfor %}
{% for d in humanoid.joints %}
      <HAnimJoint USE='{{ d }}' containerField='joints'/>
{% endfor %}
{% for d in humanoid.segments %}
      <HAnimSegment USE='{{ d }}' containerField='segments'/>
{% endfor %}
{% for d in humanoid.sites %}
      <HAnimSite USE='{{ d }}' containerField='sites'/>
{% endfor %}
"""


def _by_template(context: dict) -> str:
    return environment(True).from_string(TEMPLATE_LOOP).render(**context)


def _by_python(context: dict) -> str:
    return joint_tree(context["nodes"], context["humanoid"], context["bone"], context["metadata_name"]) + "\n"


def _repository_skeletons():
    files = sorted(p for p in ROOT.rglob("*.vh") if ".venv" not in p.parts and "node_modules" not in p.parts)
    for path in files:
        program, diagnostics, sources = analyze_file(str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path))
        if program is None or any(d.is_error for d in diagnostics):
            continue
        model = Model(program, diagnostics, sources)
        for name in model.skeleton_names:
            try:
                yield path, model, model.skeleton(name)
            except Exception:  # noqa: BLE001 - a file the IR refuses is not this test's subject
                continue


@pytest.fixture(scope="module")
def skeletons():
    import os

    here = os.getcwd()
    os.chdir(ROOT)
    try:
        return list(_repository_skeletons())
    finally:
        os.chdir(here)


def test_the_tree_is_the_template_loops_on_every_repository_file(skeletons):
    assert len(skeletons) > 20
    for path, model, skeleton in skeletons:
        for version in ("4.0", "3.3"):
            for bone in ("seed", "none"):
                context = x3d.build(skeleton, [], source=str(path), title="t", sources=model.sources, version=version, options=dataclasses.replace(x3d.Options(), bone=bone))
                assert _by_python(context) == _by_template(context), (path, version, bone)


HOSTILE = ["a&b", "<x>", "it's", 'say "hi"', "--", "a--b-", "&amp;", "\u00e9\u2003", "]]>", ""]


def _hostile_context(rng: random.Random) -> dict:
    """Template data with every string field drawn from HOSTILE (and names): escaping,
    comments and every optional part, with and without metadata and originals."""

    def text():
        return rng.choice(HOSTILE) + rng.choice(["", "n", "x1"])

    def maybe(value):
        return value if rng.random() < 0.5 else None

    def numeric():
        return Markup(" ".join(str(rng.uniform(-9, 9)) for _ in range(3)))

    bone = {"def": text()} if rng.random() < 0.7 else None
    nodes, depth = [], 0
    for _ in range(rng.randint(1, 12)):
        if depth and rng.random() < 0.3:
            depth -= 1
            nodes.append({"close": True, "pad": "      " + "  " * depth, "cpad": ""})
            continue
        segments = []
        for _ in range(rng.randint(0, 2)):
            mass = rng.random() < 0.5
            segments.append(
                {
                    "name": text(), "field_name": maybe(text()), "metadata": maybe(text()), "original": maybe(text()), "def": text(),
                    "where": text(), "mass": "0.5" if mass else None, "com": numeric(), "inertia": "1 0 0 0 1 0 0 0 1",
                    "bone": bone is not None and rng.random() < 0.5, "translation": numeric(), "rotation": numeric(), "scale": numeric(),
                    "sites": [{"name": text(), "def": text(), "where": text(), "translation": numeric(), "original": maybe(text())} for _ in range(rng.randint(0, 2))],
                }
            )
        limits = None
        if rng.random() < 0.5:
            limits = {"lower": "-1 0 0", "upper": "1 0 0.5", "orientation": maybe(numeric())}
        nodes.append(
            {
                "name": text(), "field_name": maybe(text()), "metadata": maybe(text()), "original": maybe(text()), "def": text(),
                "where": text(), "pad": "      " + "  " * depth, "cpad": "", "center": numeric(), "limits": limits,
                "segments": segments, "container": "skeleton" if not nodes else None, "close": False,
            }
        )
        depth += 1
    while depth:
        depth -= 1
        nodes.append({"close": True, "pad": "      " + "  " * depth, "cpad": ""})
    humanoid = {field: [text() for _ in range(rng.randint(0, 3))] for field in ("joints", "segments", "sites")}
    humanoid["joints"].append("root")
    return {"nodes": nodes, "humanoid": humanoid, "bone": bone, "metadata_name": rng.choice(["vhdsl_name", "a&'b"])}


def test_the_tree_is_the_template_loops_on_hostile_strings():
    rng = random.Random(14)
    for _ in range(400):
        context = _hostile_context(rng)
        assert _by_python(context) == _by_template(context)


def test_limit_texts_are_joint_limits_on_every_repository_file(skeletons):
    for path, _, skeleton in skeletons:
        _assert_limits(skeleton)


def _assert_limits(skeleton) -> None:
    texts = x3d.limit_texts(skeleton)
    for joint, text in zip(skeleton.joints, texts):
        limits = x3d.joint_limits(skeleton, joint)
        expected = None if limits is None else (numbers.shortest(limits[0]), numbers.shortest(limits[1]))
        assert text == expected, joint.name


def test_limit_texts_are_joint_limits_on_random_dofs(skeletons):
    rng = np.random.default_rng(15)
    _, _, skeleton = max(skeletons, key=lambda item: len(item[2].dofs))
    axes = [np.eye(3)[k] * s for k in range(3) for s in (1.0, -1.0)] + [np.array([0.6, 0.8, 0.0]), np.array([1.0, 1e-13, 0.0])]
    bounds = [-np.inf, np.inf, -1.5, 0.25, 0.0, 2.0]
    for _ in range(20):
        dofs = []
        for dof in skeleton.dofs:
            lo, hi = sorted(rng.choice(bounds, 2).tolist())
            kind = "rotation" if rng.random() < 0.8 else "translation"
            dofs.append(dataclasses.replace(dof, kind=kind, axis=axes[rng.integers(len(axes))], limits=(lo, hi)))
        changed = dataclasses.replace(skeleton, dofs=tuple(dofs))
        _assert_limits(changed)


def test_shortest_rows_is_shortest_per_row():
    rng = np.random.default_rng(16)
    values = np.concatenate([rng.normal(size=(50, 3)), np.array([[0.0, -0.0, 1.0], [1e16, -1e-300, 3.0], [2.5, 100.0, -7.0]])])
    assert numbers.shortest_rows(values) == [numbers.shortest(row) for row in values]
    assert numbers.shortest_rows(np.zeros((0, 3))) == []
    with pytest.raises(ValueError):
        numbers.shortest_rows(np.array([[1.0, np.nan, 0.0]]))


def test_vrml_rest_transforms_are_the_formats_per_joint(skeletons):
    from vhdsl.backends import vrml97

    for path, model, skeleton in skeletons:
        context = vrml97.build(skeleton, [], source=str(path), title="t", sources=model.sources)
        fmt = Format(skeleton.height)
        opened = [n for n in context["nodes"] if not n["close"]]
        for node, joint in zip(opened, _document_order(skeleton)):
            assert node["translation"] == fmt.exact_vec(joint.offset)
            assert node["rotation"] == fmt.exact_rotation(joint.rest_rotation)


def _document_order(skeleton):
    from vhdsl.backends.tree import children_of, walk

    children = children_of(skeleton.parents)
    return [skeleton.joints[j] for j, _, closing in walk(children, children[-1][:1]) if not closing]
