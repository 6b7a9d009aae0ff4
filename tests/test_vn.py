"""quatnav.vn: reading and writing VectorNav ASCII output.

The real VN-100 Rugged captures in $QUATNAV_VECTORNAV_DATA/vn100-rugged-ymr/ must
parse completely (the cut first and last lines of 0513test.txt rejected and
reported), and their yaw/pitch/roll must survive a trip through quaternions.
"""

from __future__ import annotations

import io
from collections import Counter
from pathlib import Path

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


@pytest.mark.parametrize("message", [*vn.FIELDS, "RRG8", "RRG9", "RRG15", "RRG27"])
@pytest.mark.parametrize("checksum", ["xor", "crc", None])
def test_format_ascii_round_trip(message: str, checksum: str | None) -> None:
    kind = {"RRG8": "YPR", "RRG9": "QTN", "RRG15": "QMR", "RRG27": "YMR"}.get(message, message)
    n = len(vn.FIELDS[kind])
    values = np.round(np.linspace(-0.9, 0.9, n), 3)
    if kind == "INS":
        values[:3] = [345600.125, 2190, 0x0206]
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
        ("WRG75", {"value1": 2.0, "value2": 4.0, "value3": 1.0, "value4": 41.0}),
    ]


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
            return [float(row[f"{name}::{a}"]) for a in axes]

        q = vec("Att::Quaternion", "wxyz")
        fields = {
            "time.time_startup": int(row["Time::TimeStartup"]),
            "time.gps_tow": int(row["Time::GpsTow"]),
            "time.gps_week": int(row["Time::GpsWeek"]),
            "time.time_status": _bits(row, "Time::TimeStatus", _OK),
            "imu.uncomp_mag": vec("IMU::UncompMag"),
            "imu.uncomp_accel": vec("IMU::UncompAccel"),
            "imu.uncomp_gyro": vec("IMU::UncompGyro"),
            "imu.temperature": [float(row["IMU::Temp"])],
            "imu.pressure": [float(row["IMU::Pres"])],
            "imu.delta_theta": [float(row["IMU::DeltaTime"]), *vec("IMU::DeltaTheta")],
            "imu.delta_vel": vec("IMU::DeltaVel"),
            "imu.mag": vec("IMU::Mag"),
            "imu.accel": vec("IMU::Accel"),
            "imu.angular_rate": vec("IMU::AngularRate"),
            "gnss1.tow": int(row["GNSS1::Tow"]),
            "gnss1.week": int(row["GNSS1::Week"]),
            "gnss1.time_info": [
                _bits(row, "GNSS1::TimeInfo::Status", _OK),
                int(row["GNSS1::TimeInfo::LeapSeconds"]),
            ],
            "attitude.yaw_pitch_roll": vec("Att::YawPitchRoll", "YPR"),
            "attitude.quaternion": q[1:] + q[:1],  # the wire is scalar last
            "attitude.ypr_uncertainty": vec("Att::YprU", "YPR"),
        }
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
