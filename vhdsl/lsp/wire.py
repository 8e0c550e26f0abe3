"""Big answers serialised once, and sent as they are.

pygls turns a handler's result into JSON on the event loop, through lsprotocol's
cattrs converter, for every request: for the outline of a big file (about a thousand
symbols, 250 kB of JSON) that is tens of milliseconds of the loop's time per request,
while an analysis holds the GIL in the worker. An answer that the server prepares in
its side thread once per analysis (the outline, the folds) is made a :class:`Prepared`
there instead: its JSON text. :class:`Protocol` sends that text inside
the response as it is, so a request for it costs the loop one string join and a write.
"""

from __future__ import annotations

import asyncio
import inspect
import json

from pygls.protocol import LanguageServerProtocol


class Prepared:
    """A request's result in wire form: ``text``, its JSON (ASCII only, so that its
    characters are its bytes). Immutable once made."""

    __slots__ = ("text",)

    def __init__(self, text: str):
        self.text = text

    @classmethod
    def of(cls, value) -> "Prepared":
        """The wire form of ``value``: plain JSON data (dicts, lists, strings, numbers;
        the protocol's camelCase field names, absent fields left out)."""
        return cls(json.dumps(value, separators=(",", ":")))

    @property
    def value(self):
        """The result as plain JSON data."""
        return json.loads(self.text)


class Protocol(LanguageServerProtocol):
    """pygls's protocol, sending a :class:`Prepared` result's JSON text as it is."""

    def _send_data(self, data):
        result = getattr(data, "result", None)
        if type(result) is not Prepared:
            return super()._send_data(data)
        writer = getattr(self, "writer", None)
        if writer is None or not getattr(self, "_include_headers", True):
            # Not pygls's stdio framing as this module knows it: the plain data goes
            # through pygls's own serialisation (the same JSON, only slower).
            data.result = result.value
            return super()._send_data(data)
        body = f'{{"id":{json.dumps(data.id)},"jsonrpc":"2.0","result":{result.text}}}'
        header = f"Content-Length: {len(body)}\r\nContent-Type: {self.CONTENT_TYPE}; charset={self.CHARSET}\r\n\r\n"
        written = writer.write((header + body).encode(self.CHARSET))
        if inspect.isawaitable(written):
            asyncio.ensure_future(written)
