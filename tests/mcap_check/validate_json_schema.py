"""Validates JSON MCAP messages against their files' own jsonschema schemas with the Python
jsonschema package (an implementation independent of qpath's writer). Reads the lines of
dump_json_channels.mjs on stdin; fails on any invalid message, on no messages, or with
--expect-null where no message has a null (a non-finite number) to check. Exit 1
without the jsonschema package."""
import json
import sys

try:
    from jsonschema import Draft7Validator
except ImportError:
    print("validate_json_schema: the Python jsonschema package is missing (python3-jsonschema)",
          file=sys.stderr)
    sys.exit(1)

validators, counts, invalid, nulls = {}, {}, 0, 0
for line in sys.stdin:
    record = json.loads(line)
    topic = record["topic"]
    if topic not in validators:
        Draft7Validator.check_schema(record["schema"])
        validators[topic] = Draft7Validator(record["schema"])
    counts[topic] = counts.get(topic, 0) + 1
    message = record["message"]
    if isinstance(message, dict):
        nulls += sum(v is None for v in message.values())
    errors = list(validators[topic].iter_errors(message))
    if errors:
        invalid += 1
        if invalid <= 3:
            print(f"{topic}: {errors[0].message} at {list(errors[0].path)}", file=sys.stderr)
print(f"validate_json_schema: {counts}, {invalid} invalid, {nulls} nulls")
if invalid or not counts or ("--expect-null" in sys.argv and nulls == 0):
    sys.exit(1)
