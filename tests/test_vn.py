"""quatnav.vn: reading and writing VectorNav ASCII output.

The real VN-100 Rugged captures in $QUATNAV_VECTORNAV_DATA/vn100-rugged-ymr/ must
parse completely (the cut first and last lines of 0513test.txt rejected and
reported), and their yaw/pitch/roll must survive a trip through quaternions.
"""

from __future__ import annotations

import functools
import io
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from helpers import NMEA_GGA, NMEA_RMC, capture_sentences, csv_cells, sentence_values

import quatnav as qn
import quatnav.vn as vn
from quatnav import _ext, simulate

CAPTURES = {"log.txt": 975, "0513test.txt": 3902}


def capture(vectornav_dir: Path, name: str) -> Path:
    path = vectornav_dir / "vn100-rugged-ymr" / name
    assert path.is_file(), f"{path} is missing"
    return path


@pytest.mark.parametrize("name", sorted(CAPTURES))
def test_real_capture_parses_completely(vectornav_dir: Path, name: str) -> None:
    path = capture(vectornav_dir, name)
    log = vn.read(path)
    ymr = log.messages["YMR"]
    assert list(log.messages) == ["YMR"]
    assert len(ymr) == CAPTURES[name]
    lines = path.read_bytes().splitlines(keepends=True)
    if name == "0513test.txt":  # cut at both ends
        assert list(log.rejected["line"]) == [1, len(lines)]
        assert list(log.rejected["reason"]) == ["garbage", "truncated"]
        assert log.rejected["offset"][0] == 0
        assert log.rejected["offset"][-1] + log.rejected["length"][-1] == log.size
    else:
        assert len(log.rejected) == 0
    # every byte is in a record or a rejected run: records run up to the next event
    starts = np.sort(np.concatenate([ymr["offset"], log.rejected["offset"]]))
    assert starts[0] == 0 and np.all(np.diff(starts) > 0)
    assert np.array_equal(ymr["line"], np.arange(len(ymr)) + (2 if name == "0513test.txt" else 1))


@pytest.mark.parametrize("name", sorted(CAPTURES))
def test_real_capture_ypr_round_trip(vectornav_dir: Path, name: str) -> None:
    """The printed yaw/pitch/roll to quaternions and back reproduce the printed values."""
    ymr = vn.read(capture(vectornav_dir, name)).messages["YMR"]
    ypr = np.stack([ymr["yaw"], ymr["pitch"], ymr["roll"]], axis=-1)
    back = qn.quat_to_ypr(qn.ypr_to_quat(ypr, degrees=True), degrees=True)
    err = np.abs((back - ypr + 180) % 360 - 180)
    assert err.max() <= 1e-12
    # the values are those printed on the line
    first = (
        capture(vectornav_dir, name).read_bytes().splitlines()[1 if name == "0513test.txt" else 0]
    )
    printed = [float(v) for v in first.split(b"*")[0].split(b",")[1:]]
    row = ymr[0]
    assert [row[f] for f, _ in vn.FIELDS["YMR"]] == printed


# --- real-world framing: the real captures in the shapes other programs save them ---------


def _ymr_values(log: vn.Log) -> np.ndarray:
    ymr = log.messages["YMR"]
    return np.column_stack([ymr[f] for f, _ in vn.FIELDS["YMR"]])


def _reasons(log: vn.Log) -> Counter:
    return Counter(str(r) for r in log.rejected["reason"])


def _streamed(data: bytes, chunk_size: int) -> list[vn.Record]:
    return list(vn.iter_messages(io.BytesIO(data), chunk_size=chunk_size))


@pytest.mark.parametrize("line_end_inside", [False, True], ids=["quote-after-checksum", "crlf"])
def test_real_capture_in_quoted_csv_cells(vectornav_dir: Path, line_end_inside: bool) -> None:
    """Each sentence of log.txt in a quoted CSV cell: every one comes out with its
    printed values, and the cells' other text is one garbage run between sentences."""
    sentences = capture_sentences(capture(vectornav_dir, "log.txt"))
    data = csv_cells(sentences, line_end_inside)
    log = vn.read(data)
    assert len(sentences) == CAPTURES["log.txt"]
    np.testing.assert_array_equal(_ymr_values(log), sentence_values(sentences))
    assert _reasons(log) == {"garbage": len(sentences) + 1}
    rows = 2 if line_end_inside else 1  # lines per row
    assert list(log.messages["YMR"]["line"]) == list(range(2, rows * len(sentences) + 2, rows))
    assert sum(log.rejected["length"]) + sum(len(s) for s in sentences) + (
        2 * len(sentences) if line_end_inside else 0
    ) == len(data)


def test_real_capture_without_final_line_end(vectornav_dir: Path) -> None:
    """A file that ends right after a checksum: its last sentence is complete, also
    for a live stream, where the parser learns only at the end that nothing follows."""
    data = capture(vectornav_dir, "log.txt").read_bytes().rstrip(b"\r\n")
    sentences = capture_sentences(capture(vectornav_dir, "log.txt"))
    log = vn.read(data)
    assert len(log.rejected) == 0
    np.testing.assert_array_equal(_ymr_values(log), sentence_values(sentences))
    for chunk_size in (1, 100, len(data)):
        records = _streamed(data, chunk_size)
        assert [r.kind for r in records] == ["ascii"] * len(sentences)
        assert records[-1].values["rate_z"] == sentence_values(sentences[-1:])[0, -1]


def test_real_capture_with_nmea_interleaved(vectornav_dir: Path) -> None:
    """A GPS receiver's $GPGGA and $GPRMC (good checksums) after every fourth sentence:
    reported as foreign, one run each; a GGA with a wrong checksum is a bad checksum."""
    sentences = capture_sentences(capture(vectornav_dir, "log.txt"))
    parts = []
    for k, s in enumerate(sentences):
        parts.append(s + b"\r\n")
        if k % 4 == 0:
            parts += [NMEA_GGA, NMEA_RMC]
    parts.append(NMEA_GGA.replace(b"*47", b"*46"))
    log = vn.read(b"".join(parts))
    np.testing.assert_array_equal(_ymr_values(log), sentence_values(sentences))
    foreign = 2 * len(sentences[::4])
    assert _reasons(log) == {"foreign sentence": foreign, "bad checksum": 1}
    assert set(log.rejected["length"][:-1]) == {len(NMEA_GGA), len(NMEA_RMC)}


def test_real_capture_after_logger_text(vectornav_dir: Path) -> None:
    """A logger's own text before each sentence (a timestamp, a note now and then),
    and sentences spliced where bytes were lost across a line end: every intact
    sentence with its values, one garbage run per gap, each splice a bad checksum."""
    sentences = capture_sentences(capture(vectornav_dir, "0513test.txt"))
    parts, kept, spliced = [b"# serial log opened, 115200 8N1\n"], [], 0
    k = 0
    while k < len(sentences):
        s = sentences[k]
        if k % 10 == 5 and k + 1 < len(sentences):
            joined = s[:40] + sentences[k + 1][40:]
            if vn.read(joined).rejected["reason"].tolist() == ["bad checksum"]:
                parts.append(b"[%09.3f] rx: %s\r\n" % (0.05 * k, joined))
                spliced += 1
                k += 2
                continue
        parts.append(b"[%09.3f] rx: %s\r\n" % (0.05 * k, s))
        kept.append(s)
        k += 1
    log = vn.read(b"".join(parts))
    np.testing.assert_array_equal(_ymr_values(log), sentence_values(kept))
    assert spliced > 300
    assert _reasons(log) == {"garbage": len(kept) + spliced, "bad checksum": spliced}


def test_real_capture_framing_is_independent_of_threads_and_chunks(
    vectornav_dir: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """CSV cells of 0513test.txt, 1.7 MB: the threads and the chunks (which fall
    inside cells and sentences) give byte for byte one thread's result."""
    data = csv_cells(capture_sentences(capture(vectornav_dir, "0513test.txt"))) * 3
    one = vn.read(data, threads=1)
    assert len(one.messages["YMR"]) == 3 * CAPTURES["0513test.txt"]
    _same(vn.read(data, threads=2), one)
    monkeypatch.setattr(vn, "_CHUNK", 300_001)
    _same(vn.read(data, threads=2), one)
    _same(vn.read(data, threads=1), one)


@pytest.mark.parametrize(
    ("checksum", "after", "records", "reasons"),
    [
        ("xor", b"", 1, {}),
        ("xor", b"\r\n", 1, {}),
        ("xor", b'"', 1, {"garbage": 1}),
        ("xor", b",x", 1, {"garbage": 1}),
        ("xor", b"\t", 1, {"garbage": 1}),
        ("xor", b" ", 1, {"garbage": 1}),
        ("xor", b"\0", 1, {"garbage": 1}),
        ("xor", b"A", 0, {"truncated": 1}),  # *HHH: no checksum field has three digits
        ("xor", b"AB", 0, {"bad checksum": 1}),  # *HHHH: a CRC-16, not this one
        ("crc", b"", 1, {}),
        ("crc", b'"', 1, {"garbage": 1}),
        ("crc", b"A", 0, {"truncated": 1}),  # *HHHHH
    ],
)
def test_sentence_ends_with_its_checksum_field(
    checksum: str, after: bytes, records: int, reasons: dict[str, int]
) -> None:
    """A sentence is complete after its checksum field, whatever byte follows, unless
    that byte could continue the field; the same for a live stream fed byte by byte."""
    data = vn.format_ascii("YPR", [10.0, -2.5, 0.25], checksum).encode().rstrip() + after
    log = vn.read(data)
    assert len(log.messages.get("YPR", ())) == records
    assert _reasons(log) == reasons
    assert _streamed(data, 1)[0].kind == ("ascii" if records else "rejected")


def test_foreign_and_bad_checksum_are_told_apart() -> None:
    gga_bad = NMEA_GGA.replace(b"*47", b"*46")
    spliced = b"$,+010.071,+000.278,-002.026*60\r\n"  # the header lost
    ypr = vn.format_ascii("YPR", [1.0, 2.0, 3.0]).encode()
    log = vn.read(NMEA_GGA + ypr + NMEA_RMC + gga_bad + spliced + b"$PGRME,15.0,M,45.0,M,25.0,M*1C")
    assert list(log.rejected["reason"]) == [
        "foreign sentence",
        "foreign sentence",
        "bad checksum",
        "bad checksum",
        "foreign sentence",
    ]
    assert len(log.messages["YPR"]) == 1


def sample_values(kind: str) -> list[float | int]:
    """Values of every field of an ASCII message that its printed widths keep exactly:
    one decimal (the INS uncertainties print one), integers where the sensor prints them,
    a GPS time of week with microseconds."""
    integers = {"gps_week": 2190, "ins_status": 0x0206, "fix": 3, "num_sats": 11}
    out: list[float | int] = []
    for k, (name, _) in enumerate(vn.FIELDS[kind]):
        if name in integers:
            out.append(integers[name])
        elif name == "gps_tow":
            out.append(345600.125)
        else:
            out.append(round(-0.9 + 0.1 * k, 1))
    return out


@pytest.mark.parametrize("message", [*vn.FIELDS, "RRG8", "RRG9", "RRG15", "RRG27"])
@pytest.mark.parametrize("checksum", ["xor", "crc", None])
def test_format_ascii_round_trip(message: str, checksum: str | None) -> None:
    kind = {"RRG8": "YPR", "RRG9": "QTN", "RRG15": "QMR", "RRG27": "YMR"}.get(message, message)
    values = sample_values(kind)
    text = vn.format_ascii(message, values, checksum=checksum).encode()
    log = vn.read(text, allow_no_checksum=checksum is None)
    assert len(log.rejected) == 0
    got = log.messages[message]
    assert [got[0][f] for f, _ in vn.FIELDS[kind]] == list(values)
    if checksum is None:  # refused unless allowed
        assert list(vn.read(text).rejected["reason"]) == ["checksum off (*XX) not allowed"]


def test_corrupted_stream_keeps_every_untouched_record() -> None:
    """ASCII lines and binary packets in turn, three in four damaged by one flipped,
    inserted or deleted byte: exactly the untouched ones come out, and the rejected
    runs cover every other byte."""
    rng = np.random.default_rng(3)
    records, intact = [], []
    for k in range(3000):
        q = qn.random(1, rng)[0]
        if k % 3 == 2:
            record = bytearray(
                vn.format_binary({"common.time_startup": k * 10**7, "common.quaternion": q})
            )
            start, end = 1, len(record)  # all after the sync byte
        else:
            record = bytearray(vn.format_ascii("QTN", q, "crc" if k % 3 else "xor").encode())
            start, end = 1, record.index(b"*")  # the checksummed text
        damage = rng.integers(4)
        if damage < 3:
            at = int(rng.integers(start, end))
            if damage == 0:
                record[at] ^= int(rng.integers(1, 256))
            elif damage == 1:
                record.insert(at, int(rng.integers(256)))
            else:
                del record[at]
        records.append(bytes(record))
        intact.append(damage == 3)
    data = b"".join(records)
    log = vn.read(data)
    offsets = np.cumsum([0] + [len(b) for b in records])[:-1]
    is_binary = np.arange(len(records)) % 3 == 2
    assert set(log.messages["QTN"]["offset"]) == set(offsets[np.array(intact) & ~is_binary])
    packets = log.messages["common.0011"]  # time_startup (bit 0) and quaternion (bit 4)
    assert set(packets["offset"]) == set(offsets[np.array(intact) & is_binary])
    np.testing.assert_array_equal(
        packets["time_startup"],
        10**7 * np.flatnonzero(np.array(intact) & is_binary),
    )
    assert sum(log.rejected["length"]) + sum(
        len(records[i]) for i in np.flatnonzero(intact)
    ) == len(data)


def test_format_binary_round_trip() -> None:
    """Every decodable field written and read back: float32 rounding only, the DCM
    sent by column and read row-major, times exact beyond 2^53 ns."""
    rng = np.random.default_rng(8)
    fields = {}
    for name, columns in vn.BINARY_FIELDS.items():
        if not name.startswith("common.") and name != "attitude.dcm":
            continue  # the other groups are written and read back in the last section
        if columns[0][1] == "ns":
            fields[name] = 2**60 + int(rng.integers(1 << 30))
        elif name in ("common.ins_status", "common.sync_in_count"):
            fields[name] = int(rng.integers(1 << 16))
        else:
            fields[name] = rng.normal(size=len(columns))
    fields["attitude.dcm"] = qn.quat_to_dcm(qn.random(1, rng)[0])
    packet = vn.format_binary(fields)
    log = vn.read(packet)
    assert len(log.rejected) == 0
    rec = log.messages["common.7fff+attitude.0008"][0]
    for name, value in fields.items():
        got = [rec[c] for c, _ in vn.BINARY_FIELDS[name]]
        if name == "attitude.dcm":
            got = [rec[f"c{i}{j}"] for i in range(3) for j in range(3)]
        if name == "common.position":  # float64 on the wire
            assert got == list(value)
        elif np.ndim(value) == 0:
            assert got == [value]
        else:
            np.testing.assert_array_equal(got, np.ravel(value).astype(np.float32))
    # the published packet B2 of the manual, from its values
    b2 = bytes.fromhex(
        "FA 01 09 00 70 05 00 03 0A 00 00 00 48 0E 2C 42 08 4C 37 C1 10 38 8B C2 D4 CB"
    )
    r = vn.read(b2).messages["common.0009"][0]
    again = vn.format_binary(
        {
            "common.time_startup": r["time_startup"],
            "common.yaw_pitch_roll": [r["yaw"], r["pitch"], r["roll"]],
        }
    )
    assert again == b2


def test_format_binary_rejects_bad_requests() -> None:
    with pytest.raises(ValueError, match="unknown binary field"):
        vn.format_binary({"common.nothing": 1})
    with pytest.raises(ValueError, match="takes 4 values"):
        vn.format_binary({"common.quaternion": [1, 2, 3]})
    with pytest.raises(ValueError, match="at least one field"):
        vn.format_binary({})
    with pytest.raises(ValueError, match="unsigned integer"):
        vn.format_binary({"common.time_startup": -5})
    with pytest.raises(ValueError, match="unsigned integer"):
        vn.format_binary({"common.ins_status": 1.5})


def test_format_ascii_rejects_bad_requests() -> None:
    with pytest.raises(ValueError, match="unknown message"):
        vn.format_ascii("ABC", [1.0])
    with pytest.raises(ValueError, match="3 fields"):
        vn.format_ascii("YPR", [1.0, 2.0])
    with pytest.raises(ValueError, match="register 256"):
        vn.format_ascii("RRG256", [1.0])


def test_read_missing_file(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        vn.read(tmp_path / "nothing.log")


def test_binary_packets_are_decoded() -> None:
    """Published binary packets (VN-100 manual example 1, VectorNav's UART example)
    between ASCII lines, one corrupted; two layouts."""
    b1 = bytes.fromhex("FA 01 08 00 93 50 2E 42 83 3E F1 3F 48 B5 04 BB 92 88")
    b2 = bytes.fromhex(
        "FA 01 09 00 70 05 00 03 0A 00 00 00 48 0E 2C 42 08 4C 37 C1 10 38 8B C2 D4 CB"
    )
    ypr = vn.format_ascii("YPR", [1.0, 2.0, 3.0]).encode()
    corrupted = bytes([*b1[:6], b1[6] ^ 1, *b1[7:]])
    log = vn.read(ypr + b1 + corrupted + b2 + ypr)
    assert len(log.messages["YPR"]) == 2
    first, second = log.messages["common.0008"], log.messages["common.0009"]
    assert list(first["offset"]) == [len(ypr)]
    np.testing.assert_allclose(first["yaw"], [43.578686], rtol=1e-7)
    np.testing.assert_allclose(first["roll"], [-2.0249654e-3], rtol=1e-7)
    assert second["time_startup"].dtype == np.int64 and list(second["time_startup"]) == [
        43000006000
    ]
    np.testing.assert_allclose(second["pitch"], [-11.456062], rtol=1e-7)
    assert list(log.rejected["reason"]) == ["bad checksum"]
    assert log.rejected["length"].sum() + 2 * len(ypr) + len(b1) + len(b2) == log.size


def test_binary_dcm_is_row_major() -> None:
    """The wire sends the DCM column by column; quatnav's C[i][j] comes out, equal to
    quat_to_dcm of the packet's own quaternion (constructed packet: yaw 90 degrees)."""
    att = bytes.fromhex(
        "FA 10 0E 00 00 00 B4 42 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 F3 04 35 3F "
        "F3 04 35 3F 00 00 00 00 00 00 80 BF 00 00 00 00 00 00 80 3F 00 00 00 00 00 00 00 00 "
        "00 00 00 00 00 00 00 00 00 00 80 3F 84 53"
    )
    rec = vn.read(att).messages["attitude.000e"][0]
    C = np.array([[rec[f"c{i}{j}"] for j in range(3)] for i in range(3)])
    q = np.array([rec["qx"], rec["qy"], rec["qz"], rec["qw"]])
    np.testing.assert_allclose(C, qn.quat_to_dcm(q), atol=1e-7)
    assert rec["yaw"] == 90.0


def _same(a: vn.Log, b: vn.Log) -> None:
    assert list(a.messages) == list(b.messages) and a.size == b.size
    for name in a.messages:
        assert a.messages[name].dtype == b.messages[name].dtype
        assert a.messages[name].tobytes() == b.messages[name].tobytes(), name
    assert a.rejected.tobytes() == b.rejected.tobytes()


def _nested_packets(n: int) -> bytes:
    """Binary packets whose payload holds a whole valid packet after 96 bytes of
    other fields: a parser started before the inner one accepts it, a parser from
    the start the outer packet, so a threaded cut there must be undone."""
    inner = bytes.fromhex("FA 01 08 00 93 50 2E 42 83 3E F1 3F 48 B5 04 BB 92 88")
    imu = np.frombuffer(inner + bytes(6), dtype="<f4").astype(np.float64)
    before = ("common.yaw_pitch_roll", "common.quaternion", "common.angular_rate")
    before += ("common.position", "common.velocity", "common.accel")
    out = []
    for k in range(n):
        fields = {"common.time_startup": k, "common.imu": imu}
        fields.update((name, [0.5] * len(vn.BINARY_FIELDS[name])) for name in before)
        packet = vn.format_binary(fields)
        assert packet.index(inner) == 100  # the float32 values keep their bytes
        out.append(packet)
    return b"".join(out)


@pytest.mark.parametrize("threads", [2, 3, 8])
def test_threads_give_exactly_the_single_thread_result(
    threads: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Large inputs are parsed on several threads and stitched; for clean ASCII,
    damaged ASCII and binary, packets a cut can fall into, and more layouts than
    kept, the result is byte for byte one thread's, whatever the chunking."""
    rng = np.random.default_rng(11)
    ascii_log = simulate.recording(240, 100, "QMR").encode()  # 3.4 MB
    damaged = bytearray(ascii_log)
    for at in rng.integers(0, len(damaged), 500):
        damaged[at] = int(rng.integers(256))
    binary = simulate.binary_recording(300, 100)
    nested = _nested_packets(30_001)  # 3.8 MB, cut inside packets
    vectors = [name for _, _, n, name, kinds, _ in _ext.BINARY_TABLE if n > 1 and "u" not in kinds]
    pairs = [(a, b) for i, a in enumerate(vectors) for b in vectors[i + 1 :]][:20]
    layouts = b"".join(  # 20 layouts: one parser keeps 16, reports the rest as unknown
        vn.format_binary(
            {name: [0.5] * len(vn.BINARY_FIELDS[name]) for name in pairs[k % len(pairs)]}
        )
        for k in range(40_000)
    )
    for data in (ascii_log, bytes(damaged), binary + ascii_log, nested, layouts):
        one = vn.read(data, threads=1)
        assert len(one.messages) > 0
        _same(vn.read(data, threads=threads), one)
    assert len(vn.read(layouts, threads=1).rejected) > 0
    monkeypatch.setattr(vn, "_CHUNK", 1_500_000)  # chunks that cut records too
    for data in (bytes(damaged), nested):
        _same(vn.read(data, threads=threads), vn.read(data, threads=1))


# --- the tables (messages, registers, reasons, row layouts): the C core's, as the
# extension exports them, and what the parser emits ---------------------------------------


def _events(data: bytes, allow_no_checksum: bool = False) -> list[tuple]:
    stream = _ext.VnStream(allow_no_checksum)
    return stream.feed(data) + stream.finish()


def _with_xor(body: str) -> str:
    return f"${body}*{_ext.checksum8(body.encode()):02X}\r\n"


def test_ascii_messages_match_the_core_table() -> None:
    table = _ext.ASCII_MESSAGES
    assert set(vn.FIELDS) == {row[0] for row in table}
    for header, count, register, _, _ in table:
        assert len(vn.FIELDS[header]) == count
        (event,) = _events(vn.format_ascii(header, [1.0] * count).encode())
        assert event[:3] == ("ascii", header, 0) and len(event[3]) == count
        if register:
            name = f"RRG{register}"
            (event,) = _events(vn.format_ascii(name, [1.0] * count).encode())
            assert event[:3] == ("ascii", header, register)
    assert vn._REGISTERS == {row[2]: row[0] for row in table if row[2]}


def test_ascii_rows_are_the_values_then_the_tail() -> None:
    for header, count, register, _, _ in _ext.ASCII_MESSAGES:
        names = [header] + ([f"RRG{register}"] if register else [])
        text = "".join(vn.format_ascii(name, [2] * count) for name in names)
        log = vn.read(("junk\r\n" + text).encode())
        for name in names:
            rows = log.messages[name]
            assert rows.dtype.names == (*(f for f, _ in vn.FIELDS[header]), *_ext.ROW_TAIL)
            assert [rows[0][f] for f, _ in vn.FIELDS[header]] == [2] * count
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
        _with_xor("GPGSA,A,3,80,71,73,79,69,,,,,,,,1.83,1.09,1.47"),  # foreign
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
    """Every field of the table in one packet: a column per value, each with a unit."""
    table = _ext.BINARY_TABLE
    assert list(vn.BINARY_FIELDS) == [name for _, _, _, name, _, _ in table]
    values: dict[str, object] = {}
    for _, _, count, name, kinds, entries in table:
        assert len(vn.BINARY_FIELDS[name]) == count == len(kinds)
        if entries is not None:
            assert len(vn.BINARY_ENTRIES[entries[0]]) == len(entries[1])
            values[name] = [[] if j == entries[2] else 1 for j in range(count)]
        else:
            values[name] = 7 if kinds == "u" else [1] * count
    log = vn.read(vn.format_binary(values))
    (kind,) = (k for k in log.messages if "/" not in k)
    assert sum(k.startswith(f"{kind}/") for k in log.messages) == 6  # SatInfo, RawMeas of 3
    row = log.messages[kind]
    cells = sum(len(cols) for cols in vn.BINARY_FIELDS.values()) + len(_ext.ROW_TAIL)
    assert row.dtype.itemsize == 8 * cells and row.dtype.names[-2:] == _ext.ROW_TAIL
    assert len(log.fields[kind]) == cells - len(_ext.ROW_TAIL)
    assert len(set(row.dtype.names)) == cells  # collisions resolved
    assert len(log.rejected) == 0


# --- the sensor's replies: $VNERR and the responses of any register ------------------


def test_error_replies_have_their_code_and_meaning() -> None:
    text = "".join(vn.format_ascii("ERR", [c]) for c in (3, 12, 255, 13))
    assert text.startswith("$VNERR,03*")
    log = vn.read(text.encode())
    errors = log.messages["ERR"]
    assert errors["code"].tolist() == [3, 12, 255, 13]
    assert errors["meaning"].tolist() == [
        "invalid checksum",
        "insufficient baud rate",
        "error buffer overflow",
        "not a listed error code",
    ]
    assert errors["line"].tolist() == [1, 2, 3, 4] and len(log.rejected) == 0
    assert vn.ERROR_CODES == dict(_ext.ERROR_CODES)
    assert sorted(vn.ERROR_CODES) == [*range(1, 13), 255]


def test_register_replies_are_records_of_their_register() -> None:
    text = (
        vn.format_ascii("RRG5", [115200])
        + vn.format_ascii("RRG21", [1.0, -0.5, 0.25, 0.0, 0.0, -9.793])
        + vn.format_ascii("RRG5", [921600])
        + vn.format_ascii("WRG6", [14])
        + _with_xor("VNRRG,01,VN-100T-CR")
        + vn.format_ascii("RRG27", [1.0] * 12)
    )
    log = vn.read(text.encode())
    assert len(log.rejected) == 0
    assert set(log.messages) == {"RRG5", "RRG21", "WRG6", "RRG1", "RRG27"}
    baud = log.messages["RRG5"]
    assert baud.dtype.names == ("count", "value1", *_ext.ROW_TAIL)
    assert baud["value1"].tolist() == [115200.0, 921600.0] and baud["line"].tolist() == [1, 3]
    ref = log.messages["RRG21"][0]
    assert ref["count"] == 6
    assert [ref[f"value{k}"] for k in range(1, 7)] == [1.0, -0.5, 0.25, 0.0, 0.0, -9.793]
    assert log.messages["WRG6"]["value1"].tolist() == [14.0]
    model = log.messages["RRG1"][0]
    assert model["count"] == 1 and np.isnan(model["value1"])
    assert log.messages["RRG27"].dtype.names[:3] == ("yaw", "pitch", "roll")


def test_register_rows_are_as_wide_as_the_longest_reply() -> None:
    text = vn.format_ascii("RRG30", [1, 2]) + vn.format_ascii("RRG30", [7, 8, 9, 10])
    rows = vn.read(text.encode()).messages["RRG30"]
    assert rows["count"].tolist() == [2, 4]
    assert rows["value4"][1] == 10.0 and np.isnan(rows["value3"][0])


def test_replies_from_a_live_stream() -> None:
    text = vn.format_ascii("ERR", [9]) + vn.format_ascii("WRG75", [2, 4, 1, 0x29])
    records = list(vn.iter_messages(io.BytesIO(text.encode()), chunk_size=5))
    assert [(r.name, r.values) for r in records] == [
        ("ERR", {"code": 9, "meaning": "unauthorized access"}),
        ("WRG75", {"count": 4, "value1": 2.0, "value2": 4.0, "value3": 1.0, "value4": 41.0}),
    ]
    assert records[1].fields == (("count", "1"), *((f"value{k}", "") for k in range(1, 5)))


def _mixed_stream(repeat: int) -> bytes:
    ymr = vn.format_ascii("YMR", [10.0, -2.0, 1.5, 0.1, 0.2, 0.3, 0.0, 0.0, -9.8, 0.01, 0, 0])
    block = (
        ymr * 3
        + vn.format_ascii("ERR", [4])
        + ymr
        + vn.format_ascii("RRG5", [115200])
        + "noise"
        + vn.format_ascii("WRG6", [14])
        + "$VNERR,04*00\r\n"  # a damaged error reply: bad checksum
    )
    return (block * repeat).encode()


def test_mixed_stream_counts_every_record_and_byte() -> None:
    data = _mixed_stream(3)
    log = vn.read(data)
    assert {k: len(v) for k, v in log.messages.items()} == {
        "YMR": 12,
        "ERR": 3,
        "RRG5": 3,
        "WRG6": 3,
    }
    assert log.messages["ERR"]["meaning"].tolist() == ["invalid command"] * 3
    assert Counter(log.rejected["reason"].tolist()) == {"garbage": 3, "bad checksum": 3}
    # the rejected runs are exactly the noise and the damaged lines: the records the rest
    assert int(log.rejected["length"].sum()) == 3 * (len("noise") + len("$VNERR,04*00\r\n"))
    assert log.size == len(data)


@pytest.mark.parametrize("threads", [1, 2])
def test_mixed_stream_is_independent_of_threads_and_chunks(
    threads: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    data = _mixed_stream(20_000)  # 4 MB
    one = vn.read(data, threads=1)
    assert len(one.messages["ERR"]) == 20_000 and len(one.messages["WRG6"]) == 20_000
    monkeypatch.setattr(vn, "_CHUNK", 999_983)  # chunks that cut records
    _same(vn.read(data, threads=threads), one)


# -- Log methods: the time of records, columns named with their units ---------------------


def timed_packets(n: int, start_ns: int, step_ns: int, field: str = "common.time_startup") -> bytes:
    """n packets with a time field and a quaternion, times start_ns + k step_ns."""
    q = simulate.trajectory(n / 100, 100)[1][:n]
    return b"".join(
        vn.format_binary({field: start_ns + k * step_ns, "common.quaternion": q[k]})
        for k in range(n)
    )


def only_kind(log: vn.Log) -> str:
    (kind,) = log.messages
    return kind


def test_log_time_of_binary_time_startup_is_exact_ns() -> None:
    """100 Hz time_startup from 1 s: 100 Hz, span 1 .. 1.99 s, the ns integers kept."""
    log = vn.read(timed_packets(100, 1_000_000_000, 10_000_000))
    t = log.time(only_kind(log))
    assert (t.source, t.unit, t.column) == ("time_startup", "ns", "time_startup_ns")
    assert t.values.dtype == np.int64
    np.testing.assert_array_equal(t.values, 1_000_000_000 + 10_000_000 * np.arange(100))
    assert t.rate == 100.0 and t.interval == 10_000_000.0
    assert t.span == (1_000_000_000, 1_990_000_000) and isinstance(t.span[0], int)
    np.testing.assert_array_equal(t.seconds, t.values * 1e-9)


def test_log_time_beyond_2_53_ns_stays_exact() -> None:
    """GPS time in ns since 1980 is past 2^53 from 2265 on; a sensor up for 105 days
    is past it in time_startup: the integers must not pass through a double."""
    start = 2**60 + 1
    log = vn.read(timed_packets(3, start, 2_500_000, "common.time_gps"))
    t = log.time(only_kind(log))
    assert t.source == "time_gps" and t.column == "time_gps_ns"
    assert [int(v) for v in t.values] == [start, start + 2_500_000, start + 5_000_000]
    assert t.rate == 400.0 and t.span == (start, start + 5_000_000)
    np.testing.assert_array_equal(t.elapsed, [0.0, 0.0025, 0.005])


def test_log_time_prefers_time_startup_to_time_gps() -> None:
    packet = vn.format_binary({"common.time_startup": 5, "common.time_gps": 7})
    log = vn.read(packet * 2)
    assert log.time(only_kind(log)).source == "time_startup"


def test_log_time_without_a_time_field_keeps_positions() -> None:
    log = vn.read(("".join(vn.format_ascii("YPR", [k, 0, 0]) for k in range(3))).encode())
    t = log.time("YPR")
    assert t == vn.RecordTime(None, "", None, None)
    assert t.rate is None and t.span is None and t.seconds is None


def records_of(fields: tuple[tuple[str, str], ...], rows: list[tuple]) -> np.ndarray:
    """Records as vn.read gives them: floats, but for the ns and count integers."""

    def kind(unit: str, name: str) -> type:
        return np.int64 if unit == "ns" or name == "gps_week" else np.float64

    dtype = [(n, kind(u, n)) for n, u in fields] + [("offset", np.int64), ("line", np.int64)]
    return np.array([(*r, 0, k + 1) for k, r in enumerate(rows)], dtype=dtype)


def test_record_time_of_the_gps_week_and_time_of_week_in_ns() -> None:
    """The Time group's GpsWeek and GpsTow: absolute GPS time in ns, across a week's end."""
    fields = (("gps_tow", "ns"), ("gps_week", "1"), ("yaw", "deg"))
    week_ns = 604_800 * 10**9
    rows = [(week_ns - 10_000_000, 2300, 0.0), (0, 2301, 0.0), (10_000_000, 2301, 0.0)]
    t = vn.record_time(records_of(fields, rows), fields)
    assert (t.source, t.unit, t.column) == ("gps_week+gps_tow", "ns", "time_gps_ns")
    assert [int(v) for v in t.values] == [
        2301 * week_ns - 10_000_000 + k * 10_000_000 for k in range(3)
    ]
    assert t.rate == 100.0


def test_record_time_of_a_binary_time_of_week_without_the_week() -> None:
    fields = (("gps_tow", "ns"), ("yaw", "deg"))
    rows = [(5_000_000_000 + 50_000_000 * k, 0.0) for k in range(4)]
    t = vn.record_time(records_of(fields, rows), fields)
    assert (t.source, t.unit, t.column) == ("gps_tow", "ns", "gps_tow_ns")
    assert t.rate == 20.0 and t.span == (5_000_000_000, 5_150_000_000)


def test_record_time_of_an_ascii_time_of_week_in_s() -> None:
    fields = (("gps_tow", "s"), ("week", "1"), ("yaw", "deg"))
    rows = [(345_600.25, 2301, 1.0), (345_600.5, 2301, 2.0), (345_600.75, 2301, 3.0)]
    t = vn.record_time(records_of(fields, rows), fields)
    assert (t.source, t.unit, t.column) == ("gps_tow", "s", "gps_tow_s")
    assert t.rate == 4.0 and t.span == (345_600.25, 345_600.75)


def test_record_time_of_the_serial_count_trailer_has_no_unit() -> None:
    """The ,T trailer counts or times as register 30 says: a rate per unit of it, no
    seconds; a record without it (NaN) is left out of the interval and span."""
    fields = (("yaw", "deg"), ("serial_status", "1"), ("serial_count", ""))
    rows = [(1.0, 0.0, np.nan), (1.0, 0.0, 1000.0), (1.0, 0.0, 1020.0), (1.0, 0.0, 1040.0)]
    t = vn.record_time(records_of(fields, rows), fields)
    assert (t.source, t.unit, t.column) == ("serial_count", "", "serial_count")
    assert t.seconds is None and t.rate == 0.05 and t.span == (1000.0, 1040.0)


@pytest.mark.parametrize(
    ("field", "column"),
    [
        (("yaw", "deg"), "yaw_deg"),
        (("accel_x", "m/s^2"), "accel_x_m_s2"),
        (("rate_x", "rad/s"), "rate_x_rad_s"),
        (("mag_x", "Gauss"), "mag_x_Gauss"),
        (("temperature", "degC"), "temperature_degC"),
        (("time_startup", "ns"), "time_startup_ns"),
        (("qw", "1"), "qw"),
        (("value1", ""), "value1"),
        (("meaning", "text"), "meaning"),
        (("fix", "%"), "fix_pct"),
    ],
)
def test_column_name_appends_a_safe_unit(field: tuple[str, str], column: str) -> None:
    assert vn.column_name(*field) == column
    assert column.replace("_", "").isalnum()


def test_to_pandas_names_columns_with_units_and_keeps_integers() -> None:
    packets = b"".join(
        vn.format_binary(
            {
                "common.time_startup": 2**62 + k,
                "common.yaw_pitch_roll": [10.0 + k, -2.0, 0.5],
                "common.ins_status": 0x1234 + k,
            }
        )
        for k in range(3)
    )
    log = vn.read(packets)
    kind = only_kind(log)
    df = log.to_pandas(kind)
    assert list(df.columns) == [
        "line", "offset", "time_startup_ns", "yaw_deg", "pitch_deg", "roll_deg", "ins_status"
    ]  # fmt: skip
    assert df["time_startup_ns"].dtype == np.int64 and df["ins_status"].dtype == np.int64
    assert list(df["time_startup_ns"]) == [2**62, 2**62 + 1, 2**62 + 2]
    assert list(df["ins_status"]) == [0x1234, 0x1235, 0x1236]
    assert list(df["yaw_deg"]) == [10.0, 11.0, 12.0]
    assert list(df["offset"]) == [0, 28, 56]  # 4 header bytes, 22 of payload, the CRC
    plain = log.to_pandas(kind, units=False)
    assert list(plain.columns) == ["line", "offset", *(f for f, _ in log.fields[kind])]


def test_fields_of_a_live_record_are_those_of_read() -> None:
    """What a live record's values are in, named as vn.read names that kind's fields."""
    ymr = vn.format_ascii("YMR", [1.0, 2.0, 3.0, 0.1, 0.2, 0.3, 0.0, 0.0, -9.8, 0.01, 0.02, 0.03])
    packet = vn.format_binary(
        {
            "common.time_startup": 1,
            "common.yaw_pitch_roll": [1.0, 2.0, 3.0],
            "attitude.yaw_pitch_roll": [1.0, 2.0, 3.0],
            "attitude.dcm": np.eye(3),
        }
    )
    data = (ymr + vn.format_ascii("RRG5", [115200])).encode() + packet
    data += vn.format_ascii("ERR", [3]).encode()
    log = vn.read(data)
    live = [r for r in vn.iter_messages(io.BytesIO(data)) if r.kind != "rejected"]
    assert sorted(r.name for r in live) == sorted(log.messages)
    for rec in live:
        assert rec.fields == log.fields[rec.name], rec.name


@functools.cache
def _messy_binary_log(seconds: int) -> tuple[bytes, list[bytes], list[bool]]:
    """The simulator's binary packets as a logger saves them: one in four damaged
    by a flipped, inserted or deleted byte, a packet holding another packet
    (`_nested_packets`, where a threaded cut may fall) after every 3rd, the
    logger's own text line after every 37th, a $VNYMR sentence after every 7th
    (one in five of those damaged too). Returns the log, its pieces and which
    pieces are intact records."""
    rng = np.random.default_rng(12)
    binary = simulate.binary_recording(seconds, 100)
    size = len(binary) // (seconds * 100)
    sentences = simulate.recording(seconds, 100, "YMR").encode().splitlines(keepends=True)
    nested = _nested_packets(1)
    pieces, intact = [], []

    def add(record: bytes, start: int, end: int, p_damage: float) -> None:
        damaged = bytearray(record)
        hit = rng.random() < p_damage
        if hit:
            at, how = int(rng.integers(start, end)), rng.integers(3)
            if how == 0:
                damaged[at] ^= int(rng.integers(1, 256))
            elif how == 1:
                damaged.insert(at, int(rng.integers(256)))
            else:
                del damaged[at]
        pieces.append(bytes(damaged))
        intact.append(not hit)

    for k in range(seconds * 100):
        add(binary[k * size : (k + 1) * size], 1, size, 0.25)  # all after the sync byte
        if k % 3 == 2:
            add(nested, 1, len(nested), 0.0)
        if k % 37 == 36:
            pieces.append(f"[logger {k / 100:9.2f} s] rx {size} bytes\r\n".encode())
            intact.append(False)
        if k % 7 == 6:
            line = sentences[k]
            add(line, 1, line.index(b"*"), 0.2)  # the checksummed text
    return b"".join(pieces), pieces, intact


def test_messy_binary_log_keeps_every_untouched_record() -> None:
    data, pieces, intact = _messy_binary_log(20)
    log = vn.read(data)
    offsets = np.cumsum([0] + [len(p) for p in pieces])[:-1]
    ascii_piece = np.array([p.startswith(b"$VN") for p in pieces])
    keep = np.array(intact)
    binary = np.concatenate(
        [log.messages[kind]["offset"] for kind in log.messages if kind != "YMR"]
    )
    assert sorted(binary) == offsets[keep & ~ascii_piece].tolist()
    assert log.messages["YMR"]["offset"].tolist() == offsets[keep & ascii_piece].tolist()
    assert int(log.rejected["length"].sum()) + sum(
        len(pieces[i]) for i in np.flatnonzero(keep)
    ) == len(data)
    assert {"garbage", "bad checksum"} <= set(log.rejected["reason"].tolist())


@pytest.mark.parametrize("chunk", [1, 7, 4096, 1_000_003, None])
@pytest.mark.parametrize("threads", [1, 2, 3, 8])
def test_messy_binary_log_is_independent_of_threads_and_chunks(
    threads: int, chunk: int | None, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Binary packets, damaged ones, nested ones, logger text and ASCII, 5 MB (a 60 kB
    prefix in chunks of 1 and 7 bytes): the threads (cut at packet candidates,
    6 pieces) and the chunks give byte for byte one thread's result on the
    whole, rejected runs included."""
    data = _messy_binary_log(400)[0]
    if chunk is not None and chunk < 100:
        data = data[:60_000]
    one = vn.read(data, threads=1)
    assert len(one.rejected) > 0 and len(one.messages) == 3
    if chunk is not None:
        monkeypatch.setattr(vn, "_CHUNK", chunk)
    _same(vn.read(data, threads=threads), one)


# --- every async ASCII message: published sentences, register reads by name, the
# trailers of register 30, field counts, chunks and threads ------------------------------

# published sentences (docs/VECTORNAV_PROTOCOL.md section 2.1), their checksums as printed,
# with the kind each is read as and its values by column
PUBLISHED = {
    "A12": (
        "$VNRRG,63,333811.902862,1694,0004,+009.500,-004.754,-000.225,+32.95602815,"
        "-096.71424297,+00171.195,-000.840,-000.396,-000.109,07.8,01.6,0.23*5F",
        "RRG63",
        [
            333811.902862,
            1694,
            0x0004,
            9.5,
            -4.754,
            -0.225,
            32.95602815,
            -96.71424297,
            171.195,
            -0.84,
            -0.396,
            -0.109,
            7.8,
            1.6,
            0.23,
        ],
    ),
    "A13": (
        "$VNINS,224159.474991,2048,8085,-149.042,+013.639,+010.915,+40.09623362,"
        "-088.20139124,+00204.179,+000.023,+000.007,-000.248,20.5,02.5,0.20*6F",
        "INS",
        [
            224159.474991,
            2048,
            0x8085,
            -149.042,
            13.639,
            10.915,
            40.09623362,
            -88.20139124,
            204.179,
            0.023,
            0.007,
            -0.248,
            20.5,
            2.5,
            0.2,
        ],
    ),
    "A14": (
        "$VNINS,000241.350006,0000,8080,-051.757,+019.129,+047.031,+00.00000000,"
        "+000.00000000,+00000.000,+000.000,+000.000,+000.000,90.0,00.0,0.00*6F",
        "INS",
        [241.350006, 0, 0x8080, -51.757, 19.129, 47.031, 0, 0, 0, 0, 0, 0, 90.0, 0, 0],
    ),
    "A16": (
        "$VNRRG,58,333733.000159,1694,3,05,+32.95622080,-096.71415970,+00169.457,"
        "-000.850,-000.580,-002.860,+005.573,+003.644,+009.760,+003.320,2.00E-08*0E",
        "RRG58",
        [
            333733.000159,
            1694,
            3,
            5,
            32.9562208,
            -96.7141597,
            169.457,
            -0.85,
            -0.58,
            -2.86,
            5.573,
            3.644,
            9.76,
            3.32,
            2e-08,
        ],
    ),
    "A17": (
        "$VNRRG,80,+0.665016,-000.119,-000.409,-000.025,+000.011,-000.084,-006.702*6A",
        "RRG80",
        [0.665016, -0.119, -0.409, -0.025, 0.011, -0.084, -6.702],
    ),
    "A11": (
        "$VNYBA,+059.745,+003.857,-004.949,+00.001,-00.008,+00.150,+00.000478,-00.000896,"
        "-00.001366*5B",
        "YBA",
        [59.745, 3.857, -4.949, 0.001, -0.008, 0.15, 0.000478, -0.000896, -0.001366],
    ),
    "A1": ("$VNRRG,8,+006.271,+000.031,-002.000*66", "RRG8", [6.271, 0.031, -2.0]),
}
# the published sentences format_ascii writes back byte for byte (the others print
# widths that differ between units and firmware: mag, gyro, register ids without "0")
REWRITTEN = ("A12", "A13", "A14", "A16", "A17")


def _message_of(kind: str) -> str:
    return vn._REGISTERS[int(kind[3:])] if kind.startswith("RRG") else kind


@pytest.mark.parametrize("name", sorted(PUBLISHED))
def test_published_sentence_values(name: str) -> None:
    text, kind, values = PUBLISHED[name]
    log = vn.read((text + "\r\n").encode())
    assert len(log.rejected) == 0 and list(log.messages) == [kind]
    fields = vn.FIELDS[_message_of(kind)]
    assert log.fields[kind] == fields
    assert [log.messages[kind][0][c] for c, _ in fields] == values
    if name in REWRITTEN:
        assert vn.format_ascii(kind, values) == text + "\r\n"


def test_integer_fields_are_integers() -> None:
    log = vn.read((PUBLISHED["A16"][0] + "\r\n" + PUBLISHED["A13"][0] + "\r\n").encode())
    gps, ins = log.messages["RRG58"], log.messages["INS"]
    assert [gps.dtype[c] for c in ("gps_week", "fix", "num_sats")] == [np.dtype(np.int64)] * 3
    assert [ins.dtype[c] for c in ("gps_week", "ins_status")] == [np.dtype(np.int64)] * 2
    assert ins.dtype["gps_tow"] == np.float64 and int(ins["ins_status"][0]) == 0x8085
    assert vn.format_ascii("INS", PUBLISHED["A13"][2]).split(",")[3] == "8085"  # hex
    with pytest.raises(ValueError, match="gps_week"):
        vn.format_ascii("GPS", [1.0, 2048.5, *sample_values("GPS")[2:]])


@pytest.mark.parametrize("kind", sorted(vn.FIELDS))
def test_every_message_and_its_register_by_name(kind: str) -> None:
    register = next(r for r, h in vn._REGISTERS.items() if h == kind)
    values = sample_values(kind)
    text = vn.format_ascii(kind, values) + vn.format_ascii(f"RRG{register}", values)
    log = vn.read(text.encode())
    assert len(log.rejected) == 0
    assert list(log.messages) == [kind, f"RRG{register}"]
    for name in log.messages:
        assert log.fields[name] == vn.FIELDS[kind]
        assert [log.messages[name][0][c] for c, _ in vn.FIELDS[kind]] == values
    records = list(vn.iter_messages(io.BytesIO(text.encode())))
    assert [r.name for r in records] == [kind, f"RRG{register}"]
    assert [list(r.values.values()) for r in records] == [values, values]


def test_register_numbers_are_the_manuals() -> None:
    """Each measurement register reads as its message (PL genRead*, SDK Registers.hpp)."""
    assert vn._REGISTERS == {
        8: "YPR", 9: "QTN", 15: "QMR", 17: "MAG", 18: "ACC", 19: "GYR", 20: "MAR",
        27: "YMR", 54: "IMU", 58: "GPS", 59: "GPE", 63: "INS", 64: "INE", 72: "ISL",
        73: "ISE", 80: "DTV", 103: "G2S", 104: "G2E", 115: "HVE", 239: "YBA", 240: "YIA",
    }  # fmt: skip
    # a register without a message stays generic
    log = vn.read(vn.format_ascii("RRG5", [115200]).encode())
    assert log.fields["RRG5"] == (("count", "1"), ("value1", ""))


@pytest.mark.parametrize("status", [None, 0x00A5])
@pytest.mark.parametrize("count", [None, 1162704])
def test_trailers_are_columns_where_present(status: int | None, count: int | None) -> None:
    values = sample_values("QMR")
    log = vn.read(vn.format_ascii("QMR", values, serial_status=status, serial_count=count).encode())
    assert len(log.rejected) == 0
    want = [
        (c, u, v) for (c, u), v in zip(vn.TRAILERS, (status, count), strict=True) if v is not None
    ]
    assert log.fields["QMR"] == vn.FIELDS["QMR"] + tuple((c, u) for c, u, _ in want)
    row = log.messages["QMR"][0]
    assert row.dtype.names == (*(c for c, _ in log.fields["QMR"]), "offset", "line")
    assert [row[c] for c, _, _ in want] == [v for _, _, v in want]
    assert [row[c] for c, _ in vn.FIELDS["QMR"]] == values
    (record,) = vn.iter_messages(
        io.BytesIO(
            vn.format_ascii("QMR", values, serial_status=status, serial_count=count).encode()
        )
    )
    assert {c: record.values[c] for c, _, _ in want} == {c: v for c, _, v in want}
    assert set(record.values) == {c for c, _ in vn.FIELDS["QMR"]} | {c for c, _, _ in want}


def test_trailers_are_nan_in_records_without_them() -> None:
    values = sample_values("INS")
    text = (
        vn.format_ascii("INS", values)
        + vn.format_ascii("INS", values, serial_count=7)
        + vn.format_ascii("INS", values, serial_status=0xFFFF, serial_count=8)
        + vn.format_ascii("YPR", [1, 2, 3])
        + vn.format_ascii("RRG63", values, serial_status=1)
    )
    log = vn.read(text.encode())
    ins = log.messages["INS"]
    assert np.isnan(ins["serial_status"][:2]).all() and ins["serial_status"][2] == 0xFFFF
    assert np.isnan(ins["serial_count"][0]) and list(ins["serial_count"][1:]) == [7, 8]
    assert log.fields["YPR"] == vn.FIELDS["YPR"]  # no record of it carried one
    assert log.fields["RRG63"] == (*vn.FIELDS["INS"], ("serial_status", "1"))
    assert [r[0] for r in vn.read(PUBLISHED["A13"][0].encode()).fields["INS"]][:3] == [
        "gps_tow",
        "gps_week",
        "ins_status",
    ]


@pytest.mark.parametrize(
    "trailer",
    [",T123,S00A5", ",S00A5,S00A5", ",S0A5", ",T+12", ",T1.5", ",T", ",S00G5", ",X12", ","],
)
def test_malformed_trailers(trailer: str) -> None:
    body = vn.format_ascii("YPR", [1, 2, 3])[1:].split("*")[0] + trailer
    assert list(vn.read(_with_xor(body).encode()).rejected["reason"]) == ["malformed"]


@pytest.mark.parametrize("kind", sorted(vn.FIELDS))
def test_wrong_field_counts_are_malformed(kind: str) -> None:
    register = next(r for r, h in vn._REGISTERS.items() if h == kind)
    for head in (f"VN{kind}", f"VNRRG,{register}"):
        fields = vn.format_ascii(kind, sample_values(kind))[1:].split("*")[0].split(",")[1:]
        fewer, more = ",".join([head, *fields[:-1]]), ",".join([head, *fields, "1.0"])
        log = vn.read((_with_xor(fewer) + _with_xor(more)).encode())
        assert list(log.rejected["reason"]) == ["malformed", "malformed"], head


def _every_message_stream(repeat: int) -> bytes:
    """Every message and its register read, with and without trailers, the sensor's
    replies and some damage between."""
    lines = []
    for k, kind in enumerate(sorted(vn.FIELDS)):
        register = next(r for r, h in vn._REGISTERS.items() if h == kind)
        status, count = [(None, None), (5, None), (None, 9), (0xFFFF, 123456)][k % 4]
        lines.append(
            vn.format_ascii(kind, sample_values(kind), serial_status=status, serial_count=count)
        )
        lines.append(vn.format_ascii(f"RRG{register}", sample_values(kind), checksum="crc"))
    lines += [vn.format_ascii("ERR", [3]), "noise", "$VNINS,1,2*00\r\n"]
    return ("".join(lines) * repeat).encode()


@pytest.mark.parametrize("threads", [1, 2])
def test_every_message_is_independent_of_threads_and_chunks(
    threads: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    data = _every_message_stream(4000)  # 9 MB
    one = vn.read(data, threads=1)
    assert {len(a) for a in one.messages.values()} == {4000}
    assert len(one.messages) == 2 * len(vn.FIELDS) + 1
    assert Counter(one.rejected["reason"].tolist()) == {"garbage": 4000, "bad checksum": 4000}
    monkeypatch.setattr(vn, "_CHUNK", 999_983)  # chunks that cut records
    _same(vn.read(data, threads=threads), one)
    small = data[: len(data) // 400]
    records = list(vn.iter_messages(io.BytesIO(small), chunk_size=7))
    assert records == list(vn.iter_messages(io.BytesIO(small), chunk_size=4096))


def test_published_trailers() -> None:
    """A7 (UM001 p.69) with each trailer, A10 with a count: the values and checksums as
    printed, and format_ascii writes A7 back."""
    a7_count = "$VNYPR,+010.071,+000.278,-002.026,T1162704*2F\r\n"
    a7_status = "$VNYPR,+010.071,+000.278,-002.026,S0000*1F\r\n"
    a10 = (
        "$VNQMR,+0.004183,+0.001149,+0.089285,+0.995997,+00.0113,-00.2384,+00.1800,+00.020,"
        "-00.092,-09.683,-00.000272,+00.000824,+00.000073,T0000000543*3D\r\n"
    )
    log = vn.read((a7_count + a7_status + a10).encode())
    assert len(log.rejected) == 0
    ypr, qmr = log.messages["YPR"], log.messages["QMR"]
    assert np.isnan(ypr["serial_status"][0]) and ypr["serial_status"][1] == 0
    assert ypr["serial_count"][0] == 1162704 and np.isnan(ypr["serial_count"][1])
    assert log.fields["QMR"][-1] == ("serial_count", "") and qmr["serial_count"][0] == 543
    assert qmr["qw"][0] == 0.995997 and qmr["rate_z"][0] == 0.000073
    values = [10.071, 0.278, -2.026]
    assert vn.format_ascii("YPR", values, serial_count=1162704) == a7_count
    assert vn.format_ascii("YPR", values, serial_status=0) == a7_status
    with pytest.raises(ValueError, match="serial_status"):
        vn.format_ascii("YPR", values, serial_status=0x10000)
    with pytest.raises(ValueError, match="serial_count"):
        vn.format_ascii("YPR", values, serial_count=-1)


# --- the whole binary protocol: every group, extension words, variable fields ---------


def _sample(name: str, kinds: str, entries: tuple | None, seed: int) -> list[object]:
    """Values of a field exact on the wire (floats k/8, integers in range, signed ones
    negative), the entries of a variable-length field as two of them."""

    def one(kind: str, j: int) -> object:
        return (j + seed) / 8 - 2 if kind == "f" else -1 - j - seed if kind == "s" else j + seed

    values: list[object] = [one(c, j) for j, c in enumerate(kinds)]
    if entries is not None:
        values[entries[2]] = [[one(c, j + e) for j, c in enumerate(entries[1])] for e in (1, 2)]
    return values


_GROUPS = ("common", "time", "imu", "gnss1", "attitude", "ins", "gnss2", "gnss3")


@pytest.mark.parametrize("group", _GROUPS)
def test_every_field_of_a_group_round_trips(group: str) -> None:
    """All the fields of one group in one packet, from the documented layouts: every
    column comes back exactly, with its unit, and the entries in their own kind."""
    fields = {
        name: _sample(name, kinds, entries, k)
        for k, (_, _, _, name, kinds, entries) in enumerate(_ext.BINARY_TABLE)
        if name.startswith(f"{group}.")
    }
    log = vn.read(vn.format_binary(fields))
    assert len(log.rejected) == 0
    (kind,) = (k for k in log.messages if "/" not in k)
    assert kind.split(".")[0] == group
    rec = log.messages[kind][0]
    for name, values in fields.items():
        entry = _ext.BINARY_TABLE[_ext_index(name)][5]
        for j, (column, unit) in enumerate(vn.BINARY_FIELDS[name]):
            assert (column, unit) in log.fields[kind]
            want = len(values[j]) if entry is not None and j == entry[2] else values[j]
            if name == "attitude.dcm":  # written row by row as given, read row-major
                want = values[j]
            assert rec[column] == want, (name, column)
        if entry is not None:
            rows = log.messages[f"{kind}/{name.replace('.', '_')}"]
            assert [list(r)[:-2] for r in rows.tolist()] == values[entry[2]]
            assert set(rows["offset"]) == {0} and set(rows["line"]) == {1}


def _ext_index(name: str) -> int:
    return [entry[3] for entry in _ext.BINARY_TABLE].index(name)


def test_binary_kinds_are_named_by_header() -> None:
    """The same header bytes give the same kind: groups in wire order with their field
    words, an extension word after a dot, GNSS3 (second group byte) last."""
    packet = vn.format_binary({"gnss3.tow": 10**12, "gnss1.status": 5, "time.gps_week": 2165})
    assert packet[:11].hex() == "fa8a100800008002000200"  # little-endian words
    log = vn.read(packet + packet)
    assert list(log.messages) == ["time.0008+gnss1.8000.0002+gnss3.0002"]
    rec = log.messages["time.0008+gnss1.8000.0002+gnss3.0002"]
    assert rec["gnss3_tow"].tolist() == [10**12] * 2 and rec["gnss1_status"].tolist() == [5, 5]
    assert rec["gps_week"].tolist() == [2165, 2165]
    records = list(vn.iter_messages(io.BytesIO(packet)))
    assert [(r.kind, r.name) for r in records] == [
        ("binary", "time.0008+gnss1.8000.0002+gnss3.0002")
    ]
    assert records[0].values == {"gps_week": 2165, "gnss1_status": 5, "gnss3_tow": 10**12}


def test_colliding_columns_take_their_group_prefix() -> None:
    """The first field in wire order keeps a name; later ones take their group's."""
    log = vn.read(
        vn.format_binary(
            {
                "common.time_startup": 1,
                "time.time_startup": 2,
                "common.position": [48.0, 9.0, 300.0],
                "ins.pos_lla": [48.5, 9.5, 301.0],
                "imu.accel": [1.0, 2.0, 3.0],
                "common.accel": [4.0, 5.0, 6.0],
            }
        )
    )
    (rec,) = log.messages["common.0141+time.0001+imu.0200+ins.0002"]
    assert (rec["time_startup"], rec["time_time_startup"]) == (1, 2)
    assert (rec["latitude"], rec["ins_latitude"]) == (48.0, 48.5)
    assert (rec["accel_x"], rec["imu_accel_x"]) == (4.0, 1.0)  # common comes first


def test_variable_length_fields_are_walked_per_packet() -> None:
    """SatInfo of 0..4 satellites in packets of one header: each packet's length found
    by walking the count, the field after it decoded where it falls, one entry row per
    satellite joined to its packet by offset and line; a logger's text between them."""
    packets = []
    for n in range(5):
        sats = [(2, 10 + s, 0x1D, 40 - s, 7, 45 - 20 * s, -170 + 90 * s) for s in range(n)]
        packets.append(
            vn.format_binary({"gnss2.sat_info": [sats], "gnss2.status": 0x100 + n}) + b"\n"
        )
        packets.append(f"logger: {n} satellites\r\n".encode())
    data = b"".join(packets)
    log = vn.read(data)
    head = log.messages["gnss2.c000.0002"]
    sats = log.messages["gnss2.c000.0002/gnss2_sat_info"]
    assert head["gnss2_sat_count"].tolist() == [0, 1, 2, 3, 4]
    assert head["gnss2_status"].tolist() == [0x100, 0x101, 0x102, 0x103, 0x104]
    assert len(sats) == 10 and sats["azimuth"].tolist()[-4:] == [-170, -80, 10, 100]
    assert sats["elevation"].tolist()[-4:] == [45, 25, 5, -15]
    joined = dict(zip(head["offset"].tolist(), head["gnss2_sat_count"].tolist(), strict=True))
    assert Counter(sats["offset"].tolist()) == {o: c for o, c in joined.items() if c}
    assert set(log.rejected["reason"]) == {"garbage"}  # the logger's text, not the packets
    assert log.rejected["length"].sum() + sum(len(p) - 1 for p in packets[::2]) == len(data)
    for chunk in (1, 7, 64):  # the same events whatever the stream's chunks
        records = [r for r in vn.iter_messages(io.BytesIO(data), chunk_size=chunk)]
        assert [r.values.get("gnss2_sat_count") for r in records if r.kind == "binary"] == [
            0,
            1,
            2,
            3,
            4,
        ]
        assert records[-2].values["gnss2_sat_info"][3]["azimuth"] == 100


def test_fields_no_source_settles_stay_unknown() -> None:
    """Time bit 10 (1 byte in UM001, absent from PL and the SDK) and an extension word
    of the common group: the packet is reported, never guessed; the next one is read."""
    good = vn.format_binary({"time.gps_week": 2165})

    def packet(header: bytes, payload: int) -> bytes:
        body = header[1:] + bytes(payload)
        return header[:1] + body + _ext.crc16(body).to_bytes(2, "big")

    time10 = packet(bytes.fromhex("fa020004"), 1)
    common_ext = packet(bytes.fromhex("fa0100800100"), 8)
    log = vn.read(time10 + good + common_ext + good)
    assert log.messages["time.0008"]["gps_week"].tolist() == [2165, 2165]
    assert list(log.rejected["reason"]) == ["unknown message or register"] * 2
    assert log.rejected["offset"].tolist() == [0, len(time10) + len(good)]


def test_format_binary_rejects_values_out_of_their_types() -> None:
    with pytest.raises(ValueError, match="signed integer"):
        vn.format_binary({"gnss1.time_info": [1, 2**63]})
    with pytest.raises(ValueError, match="out of its field's range"):
        vn.format_binary({"gnss1.time_info": [1, -129]})  # i8
    with pytest.raises(ValueError, match="out of its field's range"):
        vn.format_binary({"time.time_utc": [24, 256, 1, 0, 0, 0, 0]})  # u8 month
    with pytest.raises(ValueError, match="entries as a list"):
        vn.format_binary({"gnss1.raw_meas": [1.0, 2165]})
    with pytest.raises(ValueError, match=r"an entry of gnss1\.sat_info takes 7 values"):
        vn.format_binary({"gnss1.sat_info": [[(1, 2, 3)]]})  # 3 values of a satellite's 7
    with pytest.raises(ValueError, match="out of its field's range"):  # the SDK's 35 at most
        vn.format_binary({"gnss1.sat_info": [[(0, 1, 0, 40, 7, 10, 20)] * 36]})


def _group_packets(n: int, seed: int) -> list[bytes]:
    """Packets of Time, IMU, GNSS1 (SatInfo, RawMeas), Attitude, INS and GNSS3 fields."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        sats = [tuple(int(v) for v in rng.integers(0, 100, 7)) for _ in range(k % 4)]
        raw = [(1, 5, 0, 3, -7, 40, 9, 2.1e7 + k, -1.1e8, -1234.5)] * (k % 3)
        choice = k % 3
        if choice == 0:
            fields = {"time.time_startup": k, "imu.uncomp_mag": rng.normal(size=3)}
        elif choice == 1:
            fields = {"gnss1.sat_info": [sats], "gnss1.raw_meas": [1.5 * k, 2165, raw]}
        else:
            fields = {"ins.pos_lla": rng.normal(size=3), "gnss3.time_info": [k % 8, -18]}
        out.append(vn.format_binary(fields))
    return out


def test_damaged_packets_of_every_group_lose_only_themselves() -> None:
    """Bytes flipped, inserted or deleted in packets of the new groups: every untouched
    packet is read, every byte accounted for, the same on any number of threads."""
    rng = np.random.default_rng(21)
    packets = _group_packets(3000, 4)
    intact = []
    for k, p in enumerate(packets):
        if rng.random() < 0.3:
            b = bytearray(p)
            at = int(rng.integers(1, len(b)))
            b[at] ^= int(rng.integers(1, 256))
            packets[k] = bytes(b)
            intact.append(False)
        else:
            intact.append(True)
    data = b"".join(packets)
    log = vn.read(data, threads=1)
    offsets = np.cumsum([0] + [len(p) for p in packets])[:-1]
    got = {int(o) for kind, a in log.messages.items() if "/" not in kind for o in a["offset"]}
    assert {int(o) for o, ok in zip(offsets, intact, strict=True) if ok} <= got
    accepted = sum(len(a) for k, a in log.messages.items() if "/" not in k)
    assert accepted >= sum(intact)
    _same(vn.read(data, threads=2), log)


@pytest.mark.parametrize("threads", [2, 3])
def test_variable_packets_give_the_single_thread_result(
    threads: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    data = b"".join(_group_packets(60_000, 5))  # about 3.5 MB
    one = vn.read(data, threads=1)
    assert any("/gnss1_raw_meas" in k for k in one.messages)
    _same(vn.read(data, threads=threads), one)
    monkeypatch.setattr(vn, "_CHUNK", 999_983)  # chunks that cut packets
    _same(vn.read(data, threads=threads), one)


def _csv_rows(path: Path, k: int) -> tuple[list[str], list[list[str]]]:
    import csv

    rows = list(csv.reader(path.open()))
    return rows[0], rows[1 :: max(1, (len(rows) - 1) // k)][:k]


def _bits(row: dict[str, str], prefix: str, names: tuple[str, ...]) -> int:
    return sum(int(row[f"{prefix}::{n}"]) << i for i, n in enumerate(names))


_OK = ("timeOk", "dateOk", "utcTimeValid")


def _vec(row: dict[str, str], name: str, axes: str = "XYZ") -> list[float]:
    return [float(row[f"{name}::{a}"]) for a in axes]


def _vn310_imu_fields(row: dict[str, str]) -> dict[str, Any]:
    """The fields of the packet a row of a VN-310 IMU export was decoded from."""
    q = _vec(row, "Att::Quaternion", "wxyz")
    return {
        "time.time_startup": int(row["Time::TimeStartup"]),
        "time.gps_tow": int(row["Time::GpsTow"]),
        "time.gps_week": int(row["Time::GpsWeek"]),
        "time.time_status": _bits(row, "Time::TimeStatus", _OK),
        "imu.uncomp_mag": _vec(row, "IMU::UncompMag"),
        "imu.uncomp_accel": _vec(row, "IMU::UncompAccel"),
        "imu.uncomp_gyro": _vec(row, "IMU::UncompGyro"),
        "imu.temperature": [float(row["IMU::Temp"])],
        "imu.pressure": [float(row["IMU::Pres"])],
        "imu.delta_theta": [float(row["IMU::DeltaTime"]), *_vec(row, "IMU::DeltaTheta")],
        "imu.delta_vel": _vec(row, "IMU::DeltaVel"),
        "imu.mag": _vec(row, "IMU::Mag"),
        "imu.accel": _vec(row, "IMU::Accel"),
        "imu.angular_rate": _vec(row, "IMU::AngularRate"),
        "gnss1.tow": int(row["GNSS1::Tow"]),
        "gnss1.week": int(row["GNSS1::Week"]),
        "gnss1.time_info": [
            _bits(row, "GNSS1::TimeInfo::Status", _OK),
            int(row["GNSS1::TimeInfo::LeapSeconds"]),
        ],
        "attitude.yaw_pitch_roll": _vec(row, "Att::YawPitchRoll", "YPR"),
        "attitude.quaternion": q[1:] + q[:1],  # the wire is scalar last
        "attitude.ypr_uncertainty": _vec(row, "Att::YprU", "YPR"),
    }


def test_vn310_export_rebuilt_with_logger_text_between(vectornav_dir: Path) -> None:
    """Every row of the static VN-310 export as the packet it came from, each after a
    logger's own timestamp text: every packet comes back with the export's times (20 Hz),
    the text as garbage, the same on any threads and in 7-byte reads."""
    import csv

    with (vectornav_dir / "vn310-binary-export" / "static-vn310-imu.csv").open() as f:
        header, *lines = list(csv.reader(f))
    rows = [{h.split(" [")[0]: v for h, v in zip(header, line, strict=True)} for line in lines]
    texts = [f"{k * 0.05:10.3f} rx: ".encode() for k in range(len(rows))]
    packets = [vn.format_binary(_vn310_imu_fields(r)) for r in rows]
    data = b"".join(t + p for t, p in zip(texts, packets, strict=True))
    kind = "time.020d+imu.07fe+gnss1.1006+attitude.0106"
    log = vn.read(data)
    assert list(log.messages) == [kind] and len(log.messages[kind]) == len(rows) == 690
    got = log.messages[kind]
    assert got["time_startup"].tolist() == [int(r["Time::TimeStartup"]) for r in rows]
    np.testing.assert_array_equal(
        got["yaw"], np.float32([float(r["Att::YawPitchRoll::Y"]) for r in rows])
    )
    assert set(log.rejected["reason"]) == {"garbage"}
    assert log.rejected["length"].tolist() == [len(t) for t in texts]
    assert log.time(kind).rate == pytest.approx(20.0)
    for threads in (2, 3):
        _same(vn.read(data, threads=threads), log)
    with io.BytesIO(data) as stream:
        events = list(vn.iter_messages(stream, chunk_size=7))
    assert [e.name for e in events if e.kind == "binary"] == [kind] * len(rows)


@pytest.mark.parametrize("export", ["fixedsize-vn310-imu.csv", "static-vn310-imu.csv"])
def test_vn310_imu_exports_rebuilt(vectornav_dir: Path, export: str) -> None:
    """Packets rebuilt from rows of the VN-310 exports (Time, IMU, GNSS1, Attitude):
    the decoded columns equal the export's values, float32 as the wire has them."""
    header, rows = _csv_rows(vectornav_dir / "vn310-binary-export" / export, 12)
    # the export's column of each of ours; the export drops units on a few headers
    ours = {
        "uncomp_mag": "IMU::UncompMag",
        "uncomp_accel": "IMU::UncompAccel",
        "uncomp_rate": "IMU::UncompGyro",
        "mag": "IMU::Mag",
        "accel": "IMU::Accel",
        "rate": "IMU::AngularRate",
        "dvel": "IMU::DeltaVel",
        "dtheta": "IMU::DeltaTheta",
    }
    for line in rows:
        row = {h.split(" [")[0]: v for h, v in zip(header, line, strict=True)}

        def vec(name: str, axes: str = "XYZ", row: dict[str, str] = row) -> list[float]:
            return _vec(row, name, axes)

        q = vec("Att::Quaternion", "wxyz")
        fields = _vn310_imu_fields(row)
        log = vn.read(vn.format_binary(fields))
        (rec,) = log.messages["time.020d+imu.07fe+gnss1.1006+attitude.0106"]
        units = dict(log.fields["time.020d+imu.07fe+gnss1.1006+attitude.0106"])
        assert rec["time_startup"] == int(row["Time::TimeStartup"])
        assert rec["gps_tow"] == int(row["Time::GpsTow"]) and units["gps_tow"] == "ns"
        assert rec["gnss1_tow"] == int(row["GNSS1::Tow"]) and units["gnss1_tow"] == "ns"
        assert rec["gnss1_leap_seconds"] == int(row["GNSS1::TimeInfo::LeapSeconds"])
        assert [rec["time_status"] >> i & 1 for i in range(3)] == [
            int(row[f"Time::TimeStatus::{n}"]) for n in _OK
        ]
        for column, theirs in ours.items():
            got = [rec[f"{column}_{a}"] for a in "xyz"]
            np.testing.assert_array_equal(got, np.float32(vec(theirs)), err_msg=column)
        assert rec["temperature"] == np.float32(row["IMU::Temp"]) and units["temperature"] == "degC"
        assert rec["delta_time"] == np.float32(row["IMU::DeltaTime"]) and units["dtheta_x"] == "deg"
        assert [rec["qx"], rec["qy"], rec["qz"], rec["qw"]] == list(np.float32(q[1:] + q[:1]))
        assert [rec["yaw_u"], rec["pitch_u"], rec["roll_u"]] == list(
            np.float32(vec("Att::YprU", "YPR"))
        )


def test_vn310_gnss_export_rebuilt(vectornav_dir: Path) -> None:
    """Packets rebuilt from the VN-310 GNSS export's rows: Time (UTC, counts), GNSS1 and
    GNSS2 (SatInfo satellites, RawMeas measurements), INS; the decoded values equal the
    export's (the exporter splits flag words into bits: put back together here)."""
    header, rows = _csv_rows(
        vectornav_dir / "vn310-binary-export" / "dynamicsize-vn310-gnss.csv", 8
    )
    rows.append(list(csv_last(vectornav_dir)))
    for line in rows:
        row = {h.split(" [")[0]: v for h, v in zip(header, line, strict=True)}
        fields: dict[str, object] = {
            "time.time_utc": [
                int(row[f"Time::TimeUTC::{n}"])
                for n in ("year", "month", "day", "hour", "min", "sec", "ms")
            ],
            "time.sync_in_count": int(row["Time::SyncInCnt"]),
            "time.sync_out_count": int(row["Time::SyncOutCnt"]),
            "ins.pos_lla": [
                float(row[f"INS::PosLla::{n}"]) for n in ("latitude", "longitude", "altitude")
            ],
            "ins.pos_ecef": [float(row[f"INS::PosEcef::{a}"]) for a in "XYZ"],
            "ins.vel_ned": [float(row[f"INS::VelNed::{a}"]) for a in "NED"],
            "ins.pos_uncertainty": [float(row["INS::PosU"])],
        }
        sats: dict[str, list[list[int]]] = {}
        for g in ("GNSS1", "GNSS2"):
            cells = [
                c.split("|") for c in row[f"{g}::SatInfo::Satellites"].strip("[]").split("][") if c
            ]
            sats[g] = [
                [
                    int(c[0]),
                    int(c[1]),
                    sum(int(b) << i for i, b in enumerate(c[2:9])),
                    *map(int, c[9:]),
                ]
                for c in cells
            ]
            raw = [
                c.split("|") for c in row[f"{g}::RawMeas::Satellites"].strip("[]").split("][") if c
            ]
            meas = [
                [
                    *map(int, c[:6]),
                    sum(int(b) << i for i, b in enumerate(c[6:15])),
                    *map(float, c[15:]),
                ]
                for c in raw
            ]
            fields[f"{g.lower()}.sat_info"] = [sats[g]]
            fields[f"{g.lower()}.raw_meas"] = [
                float(row[f"{g}::RawMeas::Tow"]),
                int(row[f"{g}::RawMeas::Week"]),
                meas,
            ]
            assert len(sats[g]) == int(row[f"{g}::SatInfo::NumSats"])
            assert len(meas) == int(row[f"{g}::RawMeas::NumSats"])
        log = vn.read(vn.format_binary(fields))
        kind = "time.01c0+gnss1.c000.0001+ins.0216+gnss2.c000.0001"
        (rec,) = log.messages[kind]
        assert rec["utc_year"] == int(row["Time::TimeUTC::year"])
        assert rec["utc_ms"] == int(row["Time::TimeUTC::ms"])
        assert [rec["latitude"], rec["longitude"]] == fields["ins.pos_lla"][:2]  # float64
        assert rec["gnss1_raw_tow"] == float(row["GNSS1::RawMeas::Tow"])
        got = log.messages[f"{kind}/gnss2_sat_info"]
        assert [list(r)[:-2] for r in got.tolist()] == sats["GNSS2"]
        measured = log.messages[f"{kind}/gnss1_raw_meas"]
        want = fields["gnss1.raw_meas"][2]
        assert measured["pseudorange"].tolist() == [m[7] for m in want]  # float64
        np.testing.assert_array_equal(measured["doppler"], np.float32([m[9] for m in want]))


def csv_last(vectornav_dir: Path) -> list[str]:
    """The GNSS export's last row (the only ones with satellites are at the end)."""
    import csv

    path = vectornav_dir / "vn310-binary-export" / "dynamicsize-vn310-gnss.csv"
    return list(csv.reader(path.open()))[-1]
