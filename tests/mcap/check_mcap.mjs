// Reads MCAP files with Foxglove's reader (@mcap/core): once as a stream with every CRC
// validated (chunks and the data section), once through the summary index (McapIndexedReader,
// which checks the footer, summary and chunk indexes) reading every message with CRCs on.
// Prints one JSON object per file: channels with their schema and message counts, and the totals.
// Usage: node check_mcap.mjs FILE.mcap...   (exit 1 and a message on the first problem)
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";

const decompressHandlers = await loadDecompressHandlers();

async function check(path) {
  const bytes = new Uint8Array(await readFile(path));
  // 1. Stream: every record in order.
  const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  stream.append(bytes);
  const counts = new Map();
  const topics = new Map();
  const schemas = new Map();
  let records = 0;
  let dataEnd = false;
  for (let r; (r = stream.nextRecord()); ) {
    records++;
    if (r.type === "Schema") schemas.set(r.id, r.name);
    if (r.type === "Channel") topics.set(r.id, { topic: r.topic, schema: schemas.get(r.schemaId) ?? "", encoding: r.messageEncoding });
    if (r.type === "Message") counts.set(r.channelId, (counts.get(r.channelId) ?? 0) + 1);
    if (r.type === "DataEnd") dataEnd = true;
  }
  if (!stream.done()) throw new Error(`${path}: the stream reader did not reach the end`);
  // 2. Indexed: through the summary.
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  let indexedMessages = 0;
  for await (const m of indexed.readMessages({ validateCrcs: true })) {
    if (!indexed.channelsById.has(m.channelId)) throw new Error(`${path}: message on an unknown channel`);
    indexedMessages++;
  }
  const total = [...counts.values()].reduce((a, b) => a + b, 0);
  if (indexedMessages !== total) throw new Error(`${path}: indexed read ${indexedMessages} messages, stream read ${total}`);
  const stats = indexed.statistics;
  if (!stats || Number(stats.messageCount) !== total) throw new Error(`${path}: statistics disagree with the messages`);
  const channels = {};
  for (const [id, c] of topics) channels[c.topic] = { schema: c.schema, encoding: c.encoding, messages: counts.get(id) ?? 0 };
  return { file: path, records, messages: total, chunks: indexed.chunkIndexes.length, data_end: dataEnd, attachments: indexed.attachmentIndexes.length, channels };
}

let failed = false;
for (const path of process.argv.slice(2)) {
  try {
    console.log(JSON.stringify(await check(path)));
  } catch (e) {
    console.error(`check_mcap: ${e.message ?? e}`);
    failed = true;
  }
}
process.exit(failed ? 1 : 0);
