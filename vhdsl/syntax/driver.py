"""A faster LALR loop for well-formed input, over lark's own tables and callbacks.

lark's parser loop (``ParserState.feed_token``) looks each action up through the
parse table's dicts, hashes grammar ``Rule`` objects (in Python) to find a rule's
callback, and checks a terminal-callback dict per token: for .vh text that is about
a third of the parse. :class:`FastParser` runs the same LALR automaton — the same
states, actions and callbacks (:mod:`.parser`'s builder, wrapped by lark exactly as
lark calls it), tokens from the same scanner (:func:`.lexer.scan`) — with the actions
encoded once as ints in per-state dicts and the rules as plain tuples.

It is only ever used for success: on any failure (a syntax error, a bad frame table,
an expression too deep) it gives up, and :func:`.parser.parse_source` parses again
with lark's own loop, so every diagnostic is lark's, worded exactly as before.
"""

from __future__ import annotations

from lark.parsers.lalr_analysis import Shift

from vhdsl.syntax.lexer import VhLexer, scan


class GiveUp(Exception):
    """The fast loop met something it leaves to lark (raised for syntax errors)."""


def _give_up(position=None):
    raise GiveUp(position)


class FastParser:
    """The LALR automaton of a built lark parser (``lark.Lark`` with ``parser="lalr"``
    and :class:`~.lexer.VhLexer`), run by :meth:`parse`.

    ``actions[state]`` maps a symbol to an int: ``s >= 0`` shifts (or, for a
    nonterminal, goes) to state ``s``; ``~r`` reduces by ``rules[r]`` = (number of
    children, the rule's nonterminal, its callback)."""

    def __init__(self, lark):
        frontend = lark.parser.parser.parser  # lark's LALR _Parser: parse_table, callbacks
        table, callbacks = frontend.parse_table, frontend.callbacks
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
