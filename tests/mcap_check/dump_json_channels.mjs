// Prints every message of an MCAP file's JSON channels (schema encoding "jsonschema") as one JSON
// line {"topic", "schema", "message"}, read with the official TypeScript reader (@mcap/core), for
// validate_json_schema.py to check against the file's own schemas.
// Usage: node dump_json_channels.mjs FILE.mcap
import { open } from "node:fs/promises";

let McapIndexedReader, FileHandleReadable, loadDecompressHandlers;
try {
  ({ McapIndexedReader } = await import("@mcap/core"));
  ({ FileHandleReadable } = await import("@mcap/nodejs"));
  ({ loadDecompressHandlers } = await import("@mcap/support"));
} catch (error) {
  console.error(
    `dump_json_channels: cannot load the @mcap npm packages (${error.message}); ` +
      "run share/setup/install-node-deps.sh",
  );
  process.exit(1);
}

const handle = await open(process.argv[2], "r");
const reader = await McapIndexedReader.Initialize({
  readable: new FileHandleReadable(handle),
  decompressHandlers: await loadDecompressHandlers(),
});
const decoder = new TextDecoder();
for await (const m of reader.readMessages({ validateCrcs: true })) {
  const channel = reader.channelsById.get(m.channelId);
  const schema = reader.schemasById.get(channel.schemaId);
  if (schema?.encoding !== "jsonschema") continue;
  process.stdout.write(
    `{"topic":${JSON.stringify(channel.topic)},"schema":${decoder.decode(schema.data)},` +
      `"message":${decoder.decode(m.data)}}\n`,
  );
}
await handle.close();
