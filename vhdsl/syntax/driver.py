"""A faster LALR loop for well-formed input, over lark's own tables and callbacks.

lark's parser loop (``ParserState.feed_token``) looks each action up through the
parse table's dicts, hashes grammar ``Rule`` objects (in Python) to find a rule's
callback, and checks a terminal-callback dict per token: for .vh text that is about
a third of the parse. :class:`FastParser` runs the same LALR automaton — the same
states, actions and callbacks (:mod:`.parser`'s builder, wrapped by lark exactly as
lark calls it), tokens from the same scanner (:func:`.lexer.scan`) — with the actions
encoded once as ints in per-state dicts and the rules as plain tuples.

lark composes each rule's callback from small wrappers (``ExpandSingleChild`` for a
``?rule``, ``ChildFilterLALR_NoPlaceholders`` to splice the children of inlined
``_rules`` into their parent, ``Tree`` for an inlined rule's own value) around the
builder method. :func:`compile_callbacks` reads those wrappers and composes the same
steps without their Python-level calls: a ``?rule`` of one child is no call at all, an
inlined rule's value is a plain list (:class:`Inline`) spliced by ``+=`` — the
children every builder method receives are exactly lark's. A callback of any other
shape is called as lark built it, and if an inlined rule's is one, nothing is
composed (:func:`compile_callbacks` returns lark's callbacks unchanged).

It is only ever used for success: on any failure (a syntax error, a bad frame table,
an expression too deep) it gives up, and :func:`.parser.parse_source` parses again
with lark's own loop, so every diagnostic is lark's, worded exactly as before.
"""

from __future__ import annotations

from functools import partial

from lark.parse_tree_builder import ChildFilterLALR_NoPlaceholders, ExpandSingleChild
from lark.parsers.lalr_analysis import Shift
from lark.tree import Tree

from vhdsl.syntax.lexer import VhLexer, scan


class GiveUp(Exception):
    """The fast loop met something it leaves to lark (raised for syntax errors)."""


def _give_up(position=None):
    raise GiveUp(position)


class Inline(list):
    """The value of an inlined ``_rule`` (lark builds a Tree of it, only ever to
    splice its children into the parent's)."""

    __slots__ = ()


def _splice(pattern: tuple[bool, ...], inline: bool):
    """The children list lark's ChildFilter gives for ``pattern`` (per child: spliced
    from an inlined rule's Inline, or kept as it is). For an inlined rule whose first
    child is spliced (a list growing by left recursion: ``list SEP item``), that
    child's Inline grows in place, as lark reuses its Tree's list; any other rule gets
    a new plain list."""
    if inline and pattern[0]:
        if len(pattern) == 1:
            return lambda children: children[0]
        if not any(pattern[1:]):
            def grow(children):
                out = children[0]
                out += children[1:]
                return out

            return grow
        rest = tuple(enumerate(pattern))[1:]

        def grow_spliced(children):  # `list _item`: never copy the growing list
            out = children[0]
            for index, spliced in rest:
                if spliced:
                    out += children[index]
                else:
                    out.append(children[index])
            return out

        return grow_spliced

    def splice(children):
        out = []
        for child, spliced in zip(children, pattern):
            if spliced:
                out += child
            else:
                out.append(child)
        return Inline(out) if inline else out

    return splice


def _compose(callback, size: int):
    """lark's ``callback`` for a rule of ``size`` children as the same steps without
    its wrappers' calls. Returns (function, inline): function None means "the single
    child itself"; inline tells that the value is an :class:`Inline`. A callback of a
    shape not known here is returned as it is (inline False)."""
    steps, builder = [], callback
    while type(builder) in (ChildFilterLALR_NoPlaceholders, ExpandSingleChild):
        steps.append(builder)
        builder = builder.node_builder
    inline = isinstance(builder, partial) and builder.func is Tree and builder.args[0].startswith("_")
    splice = None
    if steps and type(steps[0]) is ChildFilterLALR_NoPlaceholders:
        include = steps.pop(0).to_include
        if [i for i, _ in include] != list(range(size)):
            return callback, False  # a filter that drops children (no keep_all_tokens)
        splice = _splice(tuple(spliced for _, spliced in include), inline)
    single = bool(steps) and type(steps[0]) is ExpandSingleChild
    if steps[single:] or (single and inline):
        return callback, False  # not an order or a mix that lark builds for this grammar
    if inline:
        # The Tree lark would build only carries its children to the parent's splice.
        return (splice or Inline), True
    if single:
        if splice is None and size == 1:
            return None, False
        inner = builder

        def builder(children):
            return children[0] if len(children) == 1 else inner(children)

    if splice is None:
        return builder, False
    built = builder
    return (lambda children: built(splice(children))), False


def compile_callbacks(rules: dict) -> dict:
    """``{rule: callback}`` with each of lark's callbacks composed by :func:`_compose`,
    or lark's own ``rules`` if an inlined rule's callback is not of a known shape."""
    out = {}
    for rule, callback in rules.items():
        composed, inline = _compose(callback, len(rule.expansion))
        if rule.origin.name.startswith("_") and not inline:
            return dict(rules)
        out[rule] = composed
    return out


class FastParser:
    """The LALR automaton of a built lark parser (``lark.Lark`` with ``parser="lalr"``
    and :class:`~.lexer.VhLexer`), run by :meth:`parse`.

    ``actions[state]`` maps a symbol to an int: ``s >= 0`` shifts (or, for a
    nonterminal, goes) to state ``s``; ``~r`` reduces by ``rules[r]`` = (number of
    children, the rule's nonterminal, its callback)."""

    def __init__(self, lark):
        frontend = lark.parser.parser.parser  # lark's LALR _Parser: parse_table, callbacks
        table, callbacks = frontend.parse_table, compile_callbacks(frontend.callbacks)
        start = lark.options.start[0]
        self.start_state = table.start_states[start]
        self.end_state = table.end_states[start]
        if any(isinstance(key, str) for key in callbacks):
            raise ValueError("terminal callbacks are not supported by the fast loop")
        rules, index = [], {}
        size = max(table.states) + 1
        self.actions = [None] * size
        self.accepts = [frozenset()] * size
        for state, row in table.states.items():
            encoded = {}
            for symbol, (action, argument) in row.items():
                if action is Shift:
                    encoded[symbol] = argument
                else:
                    key = id(argument)
                    if key not in index:
                        index[key] = len(rules)
                        rules.append((len(argument.expansion), argument.origin.name, callbacks[argument]))
                    encoded[symbol] = ~index[key]
            self.actions[state] = encoded
            self.accepts[state] = frozenset(row)
        self.rules = rules
        lexer = VhLexer(lark.lexer_conf)
        self.keywords, self.punctuation = lexer.keywords, lexer.punctuation

    def parse(self, text: str, shortcuts=None):
        """The start rule's value for ``text``; raises (GiveUp, or whatever a callback
        raised) when the text is not well-formed.

        ``shortcuts`` maps a terminal to ``(nonterminal, read)``: where that token
        would be shifted, ``read(text, position)`` may return ``(value, end)`` for a
        whole ``nonterminal`` starting there (or None to parse it token by token), and
        the automaton then goes on as if it had reduced that nonterminal — the way
        :mod:`.parser` reads the common key line in one regex match."""
        actions, rules, accepts = self.actions, self.rules, self.accepts
        shortcuts = shortcuts or {}
        states = [self.start_state]
        values = []
        push_state, push_value = states.append, values.append

        def accepted():
            return accepts[states[-1]]

        tokens = scan(text, accepted, self.keywords, self.punctuation, _give_up)
        token = next(tokens, None)
        end = self.end_state
        while True:
            # One pass per token; after the last token, the end marker "$END", which
            # is never shifted: it reduces until the start rule's end state.
            kind = "$END" if token is None else token.type
            while True:
                action = actions[states[-1]].get(kind)
                if action is None:
                    raise GiveUp(len(text) if token is None else token.start_pos)
                if action >= 0:
                    break
                # Reduce (the one place: the same for a token and for "$END").
                size, origin, callback = rules[~action]
                if callback is None:  # a `?rule` passing its one child on: the value stays
                    states[-1] = actions[states[-2]][origin]
                else:
                    if size:
                        children = values[-size:]
                        del states[-size:]
                        del values[-size:]
                    else:
                        children = []
                    push_value(callback(children))
                    push_state(actions[states[-1]][origin])
                if token is None and states[-1] == end:
                    return values[-1]
            if token is None:  # lark's table never shifts "$END"
                raise GiveUp(len(text))
            shortcut = shortcuts.get(kind)
            if shortcut is not None:
                goto = actions[states[-1]].get(shortcut[0])
                read = shortcut[1](text, token.start_pos) if goto is not None else None
                if read is not None:
                    push_state(goto)
                    push_value(read[0])
                    try:
                        token = tokens.send(read[1])
                    except StopIteration:
                        token = None
                    continue
            push_state(action)
            push_value(token)
            token = next(tokens, None)
