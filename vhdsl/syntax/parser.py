"""Text -> AST: the lark LALR parser with an inline builder.

The builder runs inside lark's LALR parser (``transformer=``), so no parse tree is
built: each rule reduces straight to its AST node. Tokens come from
:mod:`.lexer`; every token is kept so that a node's span can run from its first
keyword to its closing brace (character offsets, converted to bytes by the
SourceFile), and the builder drops the keyword and punctuation tokens before a rule's
method sees its children.

Raw lark failures are turned into VH0xx diagnostics by :mod:`.errors`;
:func:`parse_source` never raises for bad input.
"""

from __future__ import annotations

import gc
import threading
from contextlib import contextmanager

from lark import Lark, Token
from lark.exceptions import UnexpectedInput

from vhdsl.diagnostics import Diagnostic
from vhdsl.source import SourceFile, Span
from vhdsl.syntax import ast
from vhdsl.syntax.driver import FastParser
from vhdsl.syntax.frames import read_frame_table
from vhdsl.syntax.keys import _new_key_decl, _new_quantity, KeyRun, read_key, read_run  # noqa: F401 - the makers for tests
from vhdsl.syntax.grammar import grammar_text
from vhdsl.syntax.lexer import VhLexer
from vhdsl.syntax.nodes import FIELDS, make, maker, new_span, recode, unquote


#: How deeply expressions may nest: operators and signs over operands, so `1 mm + 1 mm
#: + …` may have this many terms. Deeper is VH007. Every stage that walks an
#: expression (units, the formatter, the AST's JSON and equality) recurses once per
#: level, so this bound keeps them all far from Python's recursion limit.
MAX_EXPRESSION_DEPTH = 100


class _StopParse(Exception):
    """Raised from inside the LALR loop to abandon the parse with a diagnostic (a bad
    frame table, an expression nested too deeply)."""

    def __init__(self, diagnostic: Diagnostic):
        self.diagnostic = diagnostic


# Terminals that carry information; every other token (keywords, punctuation) is
# kept by lark only so that a node's span can reach from its first keyword to its
# closing brace, and is dropped before the rule's method sees its children.
_KEPT_TERMINALS = frozenset(
    {"NAME", "NUMBER", "STRING", "UNIT", "DOF_AXIS", "DH_NAME", "GYRATION_REF", "INTERPOLATION", "LOOP", "ROOT", "FRAME_TABLE", "CARRY", "RELATIVE"}
)


class _Seq(list):
    """A list result (e.g. parameters) that remembers the bytes it spans."""

    start: int = 0
    end: int = 0


def _rule(method):
    """Wrap a builder method: compute the span over all children, drop keyword tokens.

    Children are lark Tokens (character offsets, converted here), AST nodes or _Seq
    lists (byte offsets already). The method gets the rule's :class:`Span` (its
    ``meta``: the span of its node, or ``.start``/``.end`` for a list) and the kept
    children. This runs once per reduction, so it avoids calls.
    """

    def callback(self, children):
        if not children:
            return method(self, _new_span(Span, (self.source.path, 0, 0)), children)
        first, last = children[0], children[-1]
        to_byte = self.to_byte
        if type(first) is Token:
            start = to_byte(first.start_pos) if to_byte else first.start_pos
        elif isinstance(first, _Seq):
            start = first.start
        else:
            start = first.span[1]
        if type(last) is Token:
            end = to_byte(last.end_pos) if to_byte else last.end_pos
        elif isinstance(last, _Seq):
            end = last.end
        else:
            end = last.span[2]
        kept = [c for c in children if type(c) is not Token or c.type in _KEPT_TERMINALS]
        return method(self, _new_span(Span, (self.source.path, start, end)), kept)

    callback.__name__ = method.__name__
    return callback


def _option(options: list, cls: type):
    """The first of a rule's optional parts that is a ``cls`` (None if not written):
    the parts are told apart by type, because their keywords are dropped."""
    for option in options:
        if isinstance(option, cls):
            return option
    return None


# Trusted nodes (no validation: the parser's output is well typed by construction).
_make, _maker, _new_span, _FIELDS, _set = make, maker, new_span, FIELDS, object.__setattr__


class _Builder:
    """One method per grammar rule; ``self.source`` is the file being parsed."""

    source: SourceFile
    to_byte = None  # None where token offsets are byte offsets already (see parse_source)
    latin1 = False  # the text is the file's UTF-8 bytes read as Latin-1 (see parse_source)

    # -- helpers
    def _tok(self, token: Token) -> Span:
        if self.to_byte is None:
            return _new_span(Span, (self.source.path, token.start_pos, token.end_pos))
        return Span(self.source.path, self.to_byte(token.start_pos), self.to_byte(token.end_pos))

    def _string(self, token: Token) -> str:
        """The text of a quoted STRING token, as the file's characters."""
        value = _unquote(token)
        return value if not self.latin1 or value.isascii() else recode(value)

    def _ident(self, token: Token) -> ast.Ident:
        return _make(ast.Ident, span=self._tok(token), value=str(token))

    # -- module
    def start(self, meta, items):
        return _make(ast.Module, span=Span(self.source.path, 0, len(self.source.data)), path=self.source.path, items=items)

    def use_decl(self, meta, children):
        (target,) = children
        kind = "path" if target.type == "STRING" else "module"
        value = self._string(target) if kind == "path" else str(target)
        return _make(ast.UseDecl, span=meta, target=_make(ast.Ident, span=self._tok(target), value=value), kind=kind)

    def module_name(self, meta, names):
        return Token("NAME", ".".join(str(n) for n in names), start_pos=names[0].start_pos, end_pos=names[-1].end_pos)

    # -- skeletons
    def skeleton_decl(self, meta, children):
        name, *rest = children
        params = rest.pop(0) if rest and isinstance(rest[0], list) else []
        return _make(ast.SkeletonDecl, span=meta, name=self._ident(name), params=params, items=rest)

    def param_list(self, meta, children):
        params = _Seq(c for c in children if c is not None)
        params.start, params.end = meta.start, meta.end
        return params

    def param(self, meta, children):
        name, default = children
        return _make(ast.Param, span=meta, name=self._ident(name), default=default)

    def table_decl(self, meta, children):
        return _make(ast.TableDecl, span=meta, name=self._ident(children[0]))

    def profile_decl(self, meta, children):
        return _make(ast.ProfileDecl, span=meta, name=self._ident(children[0]))

    # -- joints
    def joint_decl(self, meta, children):
        name, parent, *items = children
        return _make(ast.JointDecl, span=meta, name=self._ident(name), parent=parent, items=items)

    def root_parent(self, meta, children):
        return None

    def named_parent(self, meta, children):
        return self._ident(children[0])

    def at_decl(self, meta, children):
        return _make(ast.AtDecl, span=meta, target=children[0])

    def end_ref(self, meta, children):
        segment = self._ident(children[0]) if children else None
        return _make(ast.EndRef, span=meta, segment=segment)

    def dh_decl(self, meta, params):
        return _make(ast.DhDecl, span=meta, params=params)

    def dh_param(self, meta, children):
        name, value = children
        return _make(ast.DhParam, span=meta, name=str(name), value=value)

    def orient_decl(self, meta, children):
        axis, angle = children
        return _make(ast.OrientDecl, span=meta, axis=axis, angle=angle)

    def dof_decl(self, meta, dofs):
        return _make(ast.DofDecl, span=meta, dofs=dofs)

    def dof_spec(self, meta, children):
        axis = children[0]
        limits = children[1] if len(children) > 1 else None
        return _make(ast.DofSpec, span=meta, axis=str(axis), limits=limits)

    def limits(self, meta, children):
        lo, hi = children
        return _make(ast.Limits, span=meta, lo=lo, hi=hi)

    # -- segments and sites
    def segment_decl(self, meta, children):
        name, *items = children
        return _make(ast.SegmentDecl, span=meta, name=self._ident(name), items=items)

    def length_decl(self, meta, children):
        return _make(ast.LengthDecl, span=meta, value=children[0])

    def direction_decl(self, meta, children):
        return _make(ast.DirectionDecl, span=meta, value=children[0])

    def mass_decl(self, meta, children):
        return _make(ast.MassDecl, span=meta, value=children[0])

    def com_decl(self, meta, children):
        return _make(ast.ComDecl, span=meta, value=children[0])

    def gyration_decl(self, meta, children):
        about = str(children[1]) if len(children) > 1 else "com"
        return _make(ast.GyrationDecl, span=meta, value=children[0], about=about)

    def gyration_about(self, meta, children):
        return children[0]

    def site_decl(self, meta, children):
        name, target, *original = children
        return _make(ast.SiteDecl, span=meta, name=self._ident(name), target=target, original=original[0] if original else None)

    def original_decl(self, meta, children):
        return children[0]

    def original_name(self, meta, children):
        return _make(ast.OriginalDecl, span=meta, name=self._string(children[0]))

    def mirror_decl(self, meta, children):
        return _make(ast.MirrorDecl, span=meta, joint=self._ident(children[0]))

    # -- motions
    def motion_decl(self, meta, children):
        name, skeleton, *items = children
        if any(type(item) is KeyRun for item in items):
            return ast.MotionDecl.with_key_runs(meta, self._ident(name), self._ident(skeleton), items)
        return _make(ast.MotionDecl, span=meta, name=self._ident(name), skeleton=self._ident(skeleton), items=items)

    def duration_decl(self, meta, children):
        return _make(ast.DurationDecl, span=meta, value=children[0])

    def loop_decl(self, meta, children):
        return _make(ast.LoopDecl, span=meta, mode=str(children[0]))

    def interpolate_decl(self, meta, children):
        return _make(ast.InterpolateDecl, span=meta, kind=str(children[0]))

    def key_decl(self, meta, children):
        time, *assignments = children
        return _make(ast.KeyDecl, span=meta, time=time, assignments=[a for a in assignments if a is not None])

    def assignment(self, meta, children):
        target, value = children
        return _make(ast.Assignment, span=meta, target=target, value=value)

    def dof_ref(self, meta, children):
        joint, dof = children
        return _make(ast.DofRef, span=meta, joint=self._ident(joint), dof=str(dof))

    def rate_decl(self, meta, children):
        return _make(ast.RateDecl, span=meta, value=children[0])

    def channels_decl(self, meta, channels):
        return _make(ast.ChannelsDecl, span=meta, channels=channels)

    def channel(self, meta, children):
        target, unit = children
        return _make(ast.Channel, span=meta, target=target, unit=str(unit))

    def frames_decl(self, meta, children):
        (table,) = children
        values, problem = read_frame_table(self.source, table.start_pos, str(table))
        if problem is not None:
            raise _StopParse(problem)
        return _make(ast.FramesDecl, span=meta, values=values)

    # -- motion algebra (optional parts are told apart by type: keywords are dropped)
    def from_decl(self, meta, children):
        return _make(ast.FromDecl, span=meta, source=children[0])

    def motion_atom(self, meta, children):  # a parenthesised motion expression
        return children[0]

    def motion_ref(self, meta, children):
        return _make(ast.MotionRef, span=meta, name=self._ident(children[0]))

    def crossfade(self, meta, children):
        return _make(ast.Crossfade, span=meta, value=children[0])

    def carry(self, meta, children):
        return _make(ast.Carry, span=meta, mode=str(children[0]))

    def stride(self, meta, children):
        return _make(ast.Stride, span=meta, value=children[0])

    def layer_weight(self, meta, children):
        return _make(ast.LayerWeight, span=meta, value=children[0])

    def relative(self, meta, children):
        return _make(ast.Relative, span=meta, to=str(children[0]))

    def sequence_expr(self, meta, children):
        first, second, *options = children
        crossfade = _option(options, ast.Crossfade)
        carry = _option(options, ast.Carry)
        return _make(ast.SequenceExpr, span=meta, first=first, second=second, crossfade=crossfade, carry=carry)

    def mirror_expr(self, meta, children):
        return _make(ast.MirrorExpr, span=meta, motion=children[0])

    def reverse_expr(self, meta, children):
        return _make(ast.ReverseExpr, span=meta, motion=children[0])

    def speed_expr(self, meta, children):
        motion, factor = children
        return _make(ast.SpeedExpr, span=meta, motion=motion, factor=factor)

    def trim_expr(self, meta, children):
        motion, start, end = children
        return _make(ast.TrimExpr, span=meta, motion=motion, start=start, end=end)

    def offset_expr(self, meta, children):
        motion, shift = children
        return _make(ast.OffsetExpr, span=meta, motion=motion, shift=shift)

    def repeat_expr(self, meta, children):
        motion, count, *options = children
        stride = _option(options, ast.Stride)
        carry = _option(options, ast.Carry)
        return _make(ast.RepeatExpr, span=meta, motion=motion, count=count, stride=stride, carry=carry)

    def blend_expr(self, meta, items):
        return _make(ast.BlendExpr, span=meta, items=items)

    def blend_item(self, meta, children):
        motion, *weight = children
        weight = weight[0] if weight else None
        keys = weight if isinstance(weight, list) else None
        return _make(ast.BlendItem, span=meta, motion=motion, weight=None if keys is not None else weight, keys=keys)

    def weight_keys(self, meta, keys):
        out = _Seq(keys)
        out.start, out.end = meta.start, meta.end
        return out

    def weight_key(self, meta, children):
        time, weight = children
        return _make(ast.WeightKey, span=meta, time=time, weight=weight)

    def layer_expr(self, meta, children):
        base, additive, *options = children
        weight = _option(options, ast.LayerWeight)
        relative = _option(options, ast.Relative)
        return _make(ast.LayerExpr, span=meta, base=base, additive=additive, weight=weight, relative=relative)

    def mask_expr(self, meta, children):
        base, *parts = children
        return _make(ast.MaskExpr, span=meta, base=base, parts=parts)

    def mask_part(self, meta, children):
        motion, joint = children
        return _make(ast.MaskPart, span=meta, motion=motion, joint=self._ident(joint))

    def retarget_pair(self, meta, children):
        target, source = children
        return _make(ast.RetargetPair, span=meta, target=self._ident(target), source=self._ident(source))

    def retarget_expr(self, meta, children):
        motion, *pairs = children
        return _make(ast.RetargetExpr, span=meta, motion=motion, pairs=pairs)

    # -- constraints
    def at_time(self, meta, children):
        return _make(ast.AtTime, span=meta, time=children[0])

    def interval(self, meta, children):
        start, end = children
        return _make(ast.Interval, span=meta, start=start, end=end)

    def relative_point(self, meta, children):
        anchor, *offset = children
        return _make(ast.RelativePoint, span=meta, anchor=self._ident(anchor), offset=offset[0] if offset else None)

    def orientation(self, meta, children):
        axis, angle = children
        return _make(ast.Orientation, span=meta, axis=axis, angle=angle)

    def weight_option(self, meta, children):
        return _make(ast.WeightOption, span=meta, value=children[0])

    def moving_option(self, meta, children):
        (inner,) = children
        _set(inner, "span", meta)
        return inner

    def moving_body(self, meta, children):
        return _make(ast.MovingOption, span=meta, kind="body", root_translation=not children, start=None, end=None)

    def root_fixed(self, meta, children):
        marker = _Seq()  # a span-carrying stand-in: `except root translation` was written
        marker.start, marker.end = meta.start, meta.end
        return marker

    def moving_root(self, meta, children):
        return _make(ast.MovingOption, span=meta, kind="root", root_translation=True, start=None, end=None)

    def moving_chain(self, meta, children):
        start, end = children
        return _make(ast.MovingOption, span=meta, kind="chain", root_translation=True, start=self._ident(start), end=self._ident(end))

    def plant_decl(self, meta, children):
        target, interval, *options = children
        return _make(ast.PlantDecl, span=meta, target=self._ident(target), interval=interval, options=options)

    def pin_decl(self, meta, children):
        target, point, interval, *options = children
        return _make(ast.PinDecl, span=meta, target=self._ident(target), point=point, interval=interval, options=options)

    def reach_decl(self, meta, children):
        target, point, when, *rest = children
        orientation = rest.pop(0) if rest and isinstance(rest[0], ast.Orientation) else None
        return _make(ast.ReachDecl, span=meta, target=self._ident(target), point=point, when=when, orientation=orientation, options=rest)

    def floor_decl(self, meta, children):
        targets = [c for c in children if type(c) is Token]
        rest = [c for c in children if type(c) is not Token]
        interval = rest.pop(0) if rest and isinstance(rest[0], ast.Interval) else None
        return _make(ast.FloorDecl, span=meta, targets=[self._ident(t) for t in targets], interval=interval, options=rest)

    # -- expressions
    def quantity(self, meta, children):
        number = children[0]
        unit = str(children[1]) if len(children) > 1 and children[1] is not None else None
        return _make(ast.Quantity, span=meta, value=float(number), unit=unit)

    def name_ref(self, meta, children):
        return _make(ast.NameRef, span=meta, name=str(children[0]))

    def _deeper(self, node, *operands):
        """Record ``node``'s nesting depth (one more than its deepest operand) and stop
        the parse with VH007 past :data:`MAX_EXPRESSION_DEPTH`."""
        depths = self.depths
        depth = 1 + max(depths.get(id(o), 1) for o in operands)
        if depth > MAX_EXPRESSION_DEPTH:
            from vhdsl.diagnostics import diagnostic

            raise _StopParse(
                diagnostic(
                    "VH007",
                    f"this expression nests more than {MAX_EXPRESSION_DEPTH} levels deep",
                    node.span,
                    label="too deep",
                    help=f"an expression may have at most {MAX_EXPRESSION_DEPTH} operators and signs in a chain; split it, e.g. into parameters",
                )
            )
        depths[id(node)] = depth
        return node

    def _binop(op):
        def build(self, meta, children):
            left, right = children
            return self._deeper(_make(ast.BinOp, span=meta, op=op, left=left, right=right), left, right)

        return build

    add, sub, mul, div = _binop("+"), _binop("-"), _binop("*"), _binop("/")

    def neg(self, meta, children):
        return self._deeper(_make(ast.Neg, span=meta, operand=children[0]), children[0])

    def unary_plus(self, meta, children):
        return children[0]

    def atom(self, meta, children):  # parenthesised expression
        return children[0]

    def vector(self, meta, children):
        *components, unit = children if len(children) == 4 else (*children, None)
        return _make(ast.Vector, span=meta, components=components, unit=str(unit) if unit else None)


for _name, _method in list(vars(_Builder).items()):
    if not _name.startswith("_") and callable(_method):
        setattr(_Builder, _name, _rule(_method))


def _unquote(token: Token) -> str:
    """The text of a quoted path (see :func:`.nodes.unquote`)."""
    return unquote(str(token))


_lock = threading.Lock()
_parser: Lark | None = None
_builder = _Builder()


def lark_parser() -> Lark:
    """The shared LALR parser (built once; lark caches the tables on disk)."""
    global _parser
    if _parser is None:
        _parser = Lark(
            grammar_text(),
            parser="lalr",
            keep_all_tokens=True,
            maybe_placeholders=False,
            transformer=_builder,
            lexer=VhLexer,
            cache=True,
        )
    return _parser


# ---------------------------------------------------------------------- the key
# Keys are read by .keys: a run of consecutive simple keys becomes one KeyRun (columns,
# no node per key), which the motion's items hold until something walks its keys.


def _read_key(text: str, position: int):
    """The KeyDecl of the simple key at ``position`` and where it ends, or None to
    leave it to the token-by-token parse."""
    return read_key(text, position, _builder.source.path, _builder.depths)


def _read_run(text: str, position: int):
    """The KeyRun of the simple keys from ``position`` on and where it ends, or None
    (the key there is parsed token by token)."""
    return read_run(text, position, _builder.source.path)


def read_joint(text: str, position: int, path: str):
    """:func:`vhdsl.syntax.joints.read_joint`, imported by the first joint statement
    parsed, which rebinds this name to it: compiling the joint reader's patterns was
    the biggest part of importing the parser (about 80 ms of CPU at load 17, more than
    lark's import), and a file with no joint (a motion) never needs them."""
    global read_joint
    from vhdsl.syntax.joints import read_joint

    return read_joint(text, position, path)


def _read_joint(text: str, position: int):
    """A whole joint by :mod:`.joints`'s reader (None: token by token)."""
    return read_joint(text, position, _builder.source.path)


_SHORTCUTS = {"KEY": ("key_decl", _read_run), "JOINT": ("joint_decl", _read_joint)}

_fast: FastParser | None = None


def _fast_parser() -> FastParser:
    global _fast
    if _fast is None:
        _fast = FastParser(lark_parser())
    return _fast


#: From a text this long on (characters), a parse run with the collector on moves the
#: AST it built straight into the collector's oldest generation (:func:`_collector_paused`).
PROMOTE_AT = 64_000


@contextmanager
def _collector_paused(promote: bool = False):
    """Python's cyclic garbage collector off while a file is parsed; with ``promote``
    (a text of :data:`PROMOTE_AT` or more), once it parsed without error (the caller
    sets the list yielded to ``[True]``), what it built goes to the oldest generation.

    A parse allocates a few container objects per node (the node, its field dict,
    lists) and keeps them all, and the collector's passes are triggered by the number
    of new objects: on a big file its full passes traverse every node built so far
    again and again (20,000 key blocks: about 8 full passes, three quarters of the
    parse). The AST holds no reference cycles, and a parse leaves no cyclic garbage, so
    nothing is lost by not looking for any during the parse. Process-wide, as ``gc``
    is: the parse lock keeps it to one parse at a time, and it is only re-enabled if it
    was enabled before (the stages of a command pause it themselves around a whole
    stage, :mod:`vhdsl.bulk`, and then nothing here changes it).

    When the collector resumes, its first young pass would traverse every new object
    (a quarter of a 0.3 MB skeleton's parse) and promote them, to be traversed again by
    the next pass. With ``promote``, the young generations are collected before the
    parse (a few thousand objects at most), and after it ``gc.freeze()`` then
    ``gc.unfreeze()`` moves what the parse built straight into the oldest generation,
    without a traversal; full passes visit it there as they visit any old object.
    Only when nothing else has frozen objects (``unfreeze`` would release them)."""
    enabled = gc.isenabled()
    promote = promote and enabled and gc.get_freeze_count() == 0
    if promote:
        gc.collect(1)
    parsed = [False]
    gc.disable()
    try:
        yield parsed
    finally:
        if enabled:
            if promote and parsed[0]:
                gc.freeze()
                gc.unfreeze()
            gc.enable()


def parse_source(source: SourceFile) -> tuple[ast.Module | None, list[Diagnostic]]:
    """Parse one source file. Returns (module, []) or (None, [the syntax error])."""
    from vhdsl.syntax.errors import syntax_diagnostic

    parser = lark_parser()
    with _lock, _collector_paused(len(source.text) >= PROMOTE_AT) as parsed:
        _builder.source = source
        _builder.to_byte = None
        _builder.depths = {}
        try:
            # The fast loop first; anything it cannot finish is parsed again by lark's
            # own loop below, which words the diagnostic (see .driver). It reads a
            # file that is not ASCII as its UTF-8 bytes taken for Latin-1 characters, one
            # per byte, so that its offsets are byte offsets with no conversion: outside
            # comments and strings the language is ASCII (anything else is a syntax
            # error, which lark's loop then words on the real text), and a string's
            # text is decoded back (Builder._string, joints).
            _builder.latin1 = not source.is_ascii
            text = source.data.decode("latin-1") if _builder.latin1 else source.text
            module = _fast_parser().parse(text, _SHORTCUTS)
            parsed[0] = True
            return module, []
        except Exception:
            _builder.depths = {}
        finally:
            _builder.latin1 = False
        _builder.to_byte = None if source.is_ascii else source.char_to_byte
        try:
            module = parser.parse(source.text)
            parsed[0] = True
            return module, []
        except UnexpectedInput as error:
            return None, [syntax_diagnostic(source, error, parser)]
        except _StopParse as error:
            return None, [error.diagnostic]
        finally:
            _builder.depths = {}
