"""Read corral MCAP logs with Foxglove's Python reader (CRCs validated),
decode every message with the protobuf schema the log embeds
(mcap-protobuf-support), and check that every foxglove.* schema has the
fields of the official one (foxglove-schemas-protobuf)."""
import importlib
import sys
from pathlib import Path

from google.protobuf import descriptor_pb2
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory


def fields_of(descriptor):
    """(name, number, type, label, type name without package) of every
    field, nested messages and enums included, by message name."""
    out = {}

    def walk(message, prefix):
        key = prefix + message.name
        out[key] = sorted(
            (f.name, f.number, f.type, f.label, f.type_name.rsplit(".", 1)[-1]) for f in message.field
        )
        for nested in message.nested_type:
            walk(nested, key + ".")
        for enum in message.enum_type:
            out[key + "." + enum.name] = sorted((v.name, v.number) for v in enum.value)

    for file in descriptor.file:
        for message in file.message_type:
            walk(message, "")
        for enum in file.enum_type:
            out[enum.name] = sorted((v.name, v.number) for v in enum.value)
    return out


def official_fields(name):
    """The same table for the official foxglove.<name> and what it imports."""
    short = name.split(".", 1)[1]
    module = importlib.import_module(f"foxglove_schemas_protobuf.{short}_pb2")
    files = descriptor_pb2.FileDescriptorSet()
    seen = set()

    def add(file_descriptor):
        if file_descriptor.name in seen:
            return
        seen.add(file_descriptor.name)
        for dependency in file_descriptor.dependencies:
            add(dependency)
        proto = descriptor_pb2.FileDescriptorProto()
        file_descriptor.CopyToProto(proto)
        files.file.append(proto)

    add(module.DESCRIPTOR)
    return fields_of(files)


def check(log_path: Path, need_foxglove: bool) -> None:
    counts = {}
    checked = set()
    with open(log_path, "rb") as stream:
        reader = make_reader(stream, validate_crcs=True, decoder_factories=[DecoderFactory()])
        assert reader.get_summary() is not None, f"{log_path}: no summary"
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            if schema.encoding != "protobuf" or channel.message_encoding != "protobuf":
                raise SystemExit(f"{log_path}: {channel.topic} is not protobuf")
            name = schema.name
            counts[name] = counts.get(name, 0) + 1
            if decoded.DESCRIPTOR.full_name != name:
                raise SystemExit(f"{log_path}: {channel.topic} decoded as {decoded.DESCRIPTOR.full_name}")
            if name.startswith("foxglove.") and name not in checked:
                embedded = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
                ours, theirs = fields_of(embedded), official_fields(name)
                for message_name, fields in theirs.items():
                    if ours.get(message_name) != fields:
                        raise SystemExit(
                            f"{log_path}: {name}: {message_name} differs from the official schema:\n"
                            f"  ours     {ours.get(message_name)}\n  official {fields}"
                        )
                checked.add(name)
    if need_foxglove:
        for name in ("foxglove.SceneUpdate", "foxglove.FrameTransforms", "foxglove.Log", "corral.RobotStates", "corral.Metrics"):
            if counts.get(name, 0) == 0:
                raise SystemExit(f"{log_path}: no {name} messages")
    total = sum(counts.values())
    print(
        f"{log_path}: {total} messages decoded with their embedded schemas (CRCs checked); "
        f"official fields match for {', '.join(sorted(checked))}: "
        + ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
    )


def read_only(log_path: Path) -> None:
    """Open and read every message with CRC validation (no schema checks)."""
    with open(log_path, "rb") as stream:
        reader = make_reader(stream, validate_crcs=True)
        assert reader.get_summary() is not None, f"{log_path}: no summary"
        count = sum(1 for _ in reader.iter_messages())
    print(f"{log_path}: {count} messages read (CRCs checked)")


def main(argv):
    logs = argv[1:]
    only_read = []
    if "--read-only" in logs:
        at = logs.index("--read-only")
        only_read = logs[at + 1 :]
        logs = logs[:at]
    for log in logs:
        check(Path(log), need_foxglove=True)
    for log in only_read:
        read_only(Path(log))


if __name__ == "__main__":
    main(sys.argv)
