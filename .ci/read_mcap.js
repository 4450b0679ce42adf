// A second MCAP reader, @mcap/core (the TypeScript library Foxglove's app
// reads MCAP with): open each log through its index, decompress every zstd
// chunk, and count the messages per topic against the summary statistics.
// usage: node read_mcap.js NODE_MODULES_PREFIX LOG...
const path = require("path");
const fs = require("fs/promises");
const prefix = process.argv[2];
const { McapIndexedReader } = require(path.join(prefix, "node_modules/@mcap/core"));
const { loadDecompressHandlers } = require(path.join(prefix, "node_modules/@mcap/support"));

async function check(file) {
  const handle = await fs.open(file, "r");
  const readable = {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      await handle.read(buffer, 0, Number(length), Number(offset));
      return buffer;
    },
  };
  const reader = await McapIndexedReader.Initialize({
    readable,
    decompressHandlers: await loadDecompressHandlers(),
  });
  const counts = new Map();
  let total = 0n;
  for await (const message of reader.readMessages()) {
    const topic = reader.channelsById.get(message.channelId).topic;
    counts.set(topic, (counts.get(topic) ?? 0) + 1);
    total += 1n;
  }
  await handle.close();
  const expected = reader.statistics.messageCount;
  if (total !== expected) {
    throw new Error(`${file}: read ${total} messages, the statistics say ${expected}`);
  }
  const schemas = [...reader.schemasById.values()].map((s) => `${s.name} (${s.encoding})`);
  console.log(`${file}: @mcap/core read ${total} messages in ${counts.size} topics; schemas ${schemas.join(", ")}`);
}

(async () => {
  for (const file of process.argv.slice(3)) {
    await check(file);
  }
})().catch((error) => {
  console.error(error.message ?? error);
  process.exit(1);
});
