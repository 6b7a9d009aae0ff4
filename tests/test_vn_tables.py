"""quatnav.vn's tables (messages, registers, reasons, row layouts) agree with the C
core's, which the extension exports, and with what the parser emits."""

from __future__ import annotations

import numpy as np

import quatnav.vn as vn
from quatnav import _ext


def _events(data: bytes, allow_no_checksum: bool = False) -> list[tuple]:
    stream = _ext.VnStream(allow_no_checksum)
    return stream.feed(data) + stream.finish()


def _with_xor(body: str) -> str:
    return f"${body}*{_ext.checksum8(body.encode()):02X}\r\n"


def test_ascii_messages_match_the_core_table() -> None:
    table = _ext.ASCII_MESSAGES
    assert set(vn.FIELDS) == {header for header, _, _ in table}
    for header, count, register in table:
        assert len(vn.FIELDS[header]) == count
        (event,) = _events(vn.format_ascii(header, [1.0] * count).encode())
        assert event[:3] == ("ascii", header, 0) and len(event[3]) == count
        if register:
            name = f"RRG{register}"
            (event,) = _events(vn.format_ascii(name, [1.0] * count).encode())
            assert event[:3] == ("ascii", header, register)
    assert vn._REGISTERS == {reg: header for header, _, reg in table if reg}


def test_ascii_rows_are_the_values_then_the_tail() -> None:
    for header, count, register in _ext.ASCII_MESSAGES:
        names = [header] + ([f"RRG{register}"] if register else [])
        text = "".join(vn.format_ascii(name, [2.0] * count) for name in names)
        log = vn.read(("junk\r\n" + text).encode())
        for name in names:
            rows = log.messages[name]
            assert rows.dtype.names == (*(f for f, _ in vn.FIELDS[header]), *_ext.ROW_TAIL)
            assert rows.dtype.itemsize == 8 * (count + len(_ext.ROW_TAIL))
        first = log.messages[names[0]][0]
        assert (first["offset"], first["line"]) == (6, 2)


def test_reasons_are_the_core_reasons_and_all_are_emitted() -> None:
    assert vn.REASONS == dict(_ext.REASONS)
    assert all(len(name) <= 30 for name in vn.REASONS.values())  # the U30 of Log.rejected
    good = vn.format_ascii("YPR", [1.0, 2.0, 3.0])
    runs = [
        "$VNYPR,1,2,3*00\r\n",  # bad checksum
        good.replace(good[-4:-2], "XX"),  # checksums off, not allowed
        _with_xor("VNYPX,1,2,3"),  # unknown
        _with_xor("VNYPR,1,2"),  # malformed: too few values
        "junk",  # garbage
        good[:12],  # truncated by the end of the stream
    ]
    data = "".join(runs).encode()
    emitted = {e[1] for e in _events(data) if e[0] == "rejected"}
    assert emitted == set(vn.REASONS)
    assert set(vn.read(data).rejected["reason"]) == set(vn.REASONS.values())


def test_rejected_rows_are_the_stream_events() -> None:
    data = b"junk$VNYPR,1,2,3*00\r\nmore junk\n" + vn.format_ascii("QTN", [0, 0, 0, 1]).encode()
    rejected = vn.read(data).rejected
    assert rejected.dtype.names == _ext.REJECTED_ROW
    events = [e for e in _events(data) if e[0] == "rejected"]
    assert [(r["offset"], r["length"], r["line"], r["reason"]) for r in rejected] == [
        (offset, length, line, vn.REASONS[code]) for _, code, offset, length, line in events
    ]


def test_binary_rows_follow_the_core_field_table() -> None:
    table = _ext.BINARY_TABLE
    assert list(vn.BINARY_FIELDS) == [name for _, _, _, name, _ in table]
    values = {}
    for _, _, count, name, is_integer in table:
        assert len(vn.BINARY_FIELDS[name]) == (1 if is_integer else count)
        values[name] = 7 if is_integer else np.full(count, 0.5)
    log = vn.read(vn.format_binary(values))
    row = log.messages["binary"]
    cells = sum(len(cols) for cols in vn.BINARY_FIELDS.values()) + len(_ext.ROW_TAIL)
    assert row.dtype.itemsize == 8 * cells and row.dtype.names[-2:] == _ext.ROW_TAIL
    assert len(log.rejected) == 0
