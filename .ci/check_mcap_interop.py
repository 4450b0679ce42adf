"""Read corral MCAP logs with Foxglove's Python reader (CRCs validated) and
check every foxglove.* message against the official schema of its name."""
import json
import sys
from pathlib import Path

import jsonschema
from mcap.reader import make_reader


def check(log_path: Path, schema_dir: Path, need_foxglove: bool) -> None:
    validators = {}
    counts = {}
    with open(log_path, "rb") as stream:
        reader = make_reader(stream, validate_crcs=True)
        summary = reader.get_summary()
        assert summary is not None, f"{log_path}: no summary"
        for schema, channel, message in reader.iter_messages():
            if channel.message_encoding != "json":
                raise SystemExit(f"{log_path}: {channel.topic} is not json")
            payload = json.loads(message.data)
            name = schema.name
            counts[name] = counts.get(name, 0) + 1
            if name.startswith("foxglove."):
                if name not in validators:
                    official = json.loads((schema_dir / f"{name}.json").read_text())
                    embedded = json.loads(schema.data)
                    if embedded != official:
                        raise SystemExit(f"{log_path}: embedded schema {name} differs from the official one")
                    validators[name] = jsonschema.Draft7Validator(official)
                errors = sorted(validators[name].iter_errors(payload), key=lambda e: list(e.path))
                if errors:
                    first = errors[0]
                    raise SystemExit(f"{log_path}: {channel.topic} at {message.log_time}: {first.message} at {list(first.path)}")
            else:
                jsonschema.validate(payload, json.loads(schema.data))
    if need_foxglove:
        for name in ("foxglove.SceneUpdate", "foxglove.FrameTransforms", "foxglove.Log"):
            if counts.get(name, 0) == 0:
                raise SystemExit(f"{log_path}: no {name} messages")
    total = sum(counts.values())
    print(f"{log_path}: {total} messages valid (CRCs checked): " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))


def read_only(log_path: Path) -> None:
    """Open and read every message with CRC validation (no schema checks)."""
    with open(log_path, "rb") as stream:
        reader = make_reader(stream, validate_crcs=True)
        assert reader.get_summary() is not None, f"{log_path}: no summary"
        count = sum(1 for _ in reader.iter_messages())
    print(f"{log_path}: {count} messages read (CRCs checked)")


if __name__ == "__main__":
    # check_mcap_interop.py SCHEMA_DIR LOG... [--read-only LOG...]
    schema_dir = Path(sys.argv[1])
    args = sys.argv[2:]
    split = args.index("--read-only") if "--read-only" in args else len(args)
    for log in args[:split]:
        check(Path(log), schema_dir, need_foxglove=True)
    for log in args[split + 1:]:
        read_only(Path(log))
