"""A small reader of MCAP files (https://mcap.dev/spec) for the project's tools: streams the
messages of the topics asked for, in file order, decompressing zstd or lz4 chunks. It reads
what `echelon record --mcap` writes and any conforming file; it checks the chunks' CRCs.

    from mcap_reader import messages
    for topic, log_time_ns, data in messages("run.mcap", {"/echelon/trajectory"}): ...
"""
import struct
import zlib

MAGIC = b"\x89MCAP0\r\n"
OP_CHANNEL, OP_MESSAGE, OP_CHUNK, OP_DATA_END = 0x04, 0x05, 0x06, 0x0F


class McapError(Exception):
    pass


def _decompress(compression, data, size):
    if compression == "":
        return data
    if compression == "zstd":
        import zstandard  # python3-zstandard

        return zstandard.ZstdDecompressor().decompress(data, max_output_size=size)
    if compression == "lz4":
        import lz4.frame  # python3-lz4

        return lz4.frame.decompress(data)
    raise McapError("chunk compression %r is not supported" % compression)


def _string(buf, at):
    (n,) = struct.unpack_from("<I", buf, at)
    return buf[at + 4:at + 4 + n].decode(), at + 4 + n


def _records(buf, at, end):
    while at + 9 <= end:
        op, length = struct.unpack_from("<BQ", buf, at)
        if at + 9 + length > end:
            return  # a file cut off mid-record: what came before it is read
        yield op, buf, at + 9, at + 9 + length
        at += 9 + length


def messages(path, topics=None):
    """(topic, log_time_ns, data) of every message on `topics` (all when None)."""
    with open(path, "rb") as f:
        buf = f.read()
    if not buf.startswith(MAGIC):
        raise McapError("%s: not an MCAP file" % path)
    channels = {}

    def walk(b, start, end):
        for op, rb, at, stop in _records(b, start, end):
            if op == OP_CHANNEL:
                cid, _schema = struct.unpack_from("<HH", rb, at)
                topic, _ = _string(rb, at + 4)
                channels[cid] = topic
            elif op == OP_MESSAGE:
                cid, _seq, log_time, _pub = struct.unpack_from("<HIQQ", rb, at)
                topic = channels.get(cid)
                if topic is None:
                    raise McapError("%s: a message on channel %d, never declared" % (path, cid))
                if topics is None or topic in topics:
                    yield topic, log_time, bytes(rb[at + 22:stop])
            elif op == OP_CHUNK:
                _start, _end, size, crc = struct.unpack_from("<QQQI", rb, at)
                compression, p = _string(rb, at + 28)
                (n,) = struct.unpack_from("<Q", rb, p)
                plain = _decompress(compression, rb[p + 8:p + 8 + n], size)
                if crc and zlib.crc32(plain) != crc:
                    raise McapError("%s: a chunk fails its CRC" % path)
                yield from walk(plain, 0, len(plain))
            elif op == OP_DATA_END:
                return

    yield from walk(buf, len(MAGIC), len(buf))
