// Reads an MCAP file with Foxglove's reader (@mcap/core) and checks it against the
// specification as that reader sees it: the stream reader parses every record in order with
// CRCs validated; the data section's CRC is recomputed; the indexed reader opens the summary
// (summary CRC, chunk indexes, statistics) and reads every message, attachment and metadata
// record through the indexes. Prints what it found as JSON; exits 1 on any disagreement.
//
//   node read_mcap.mjs FILE [--messages N] [--attachments N] [--metadata N] [--topic T ...] [--jpeg N] [--cut 1]
//
// Every JSON message must parse; a foxglove.CompressedImage must hold a whole JPEG and a
// foxglove.PointCloud whole float32 points. --jpeg N: at least N such stills.
//
// --cut 1: the log was cut (a kill -9): only the stream reader's part, which must read every
// record up to the cut without an error; the file may end anywhere after that.
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import { decompress } from "fzstd";

const args = process.argv.slice(2);
if (args.length < 1) {
  console.error("usage: node read_mcap.mjs FILE [--messages N] [--attachments N] [--metadata N] [--topic T ...]");
  process.exit(2);
}
const file = args[0];
const expected = { topics: [] };
for (let i = 1; i < args.length; i += 2) {
  const key = args[i].replace(/^--/, "");
  if (key === "topic") expected.topics.push(args[i + 1]);
  else expected[key] = Number(args[i + 1]);
}

const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); };
const decompressHandlers = { zstd: (buffer, size) => decompress(buffer, new Uint8Array(Number(size))) };

const bytes = new Uint8Array(await readFile(file));

// 1. Every record in order, as a streaming reader sees the file.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true, includeChunks: true });
stream.append(bytes);
const counts = {};
let streamMessages = 0;
let dataEnd;
let offset = 0;
try {
  for (let record; (record = stream.nextRecord()); ) {
    counts[record.type] = (counts[record.type] ?? 0) + 1;
    if (record.type === "Message") streamMessages++;
    if (record.type === "DataEnd") dataEnd = record;
  }
} catch (error) {
  failures.push(`stream reader: ${error.message}`);
}
if (expected.cut) {
  check(streamMessages > 0, "no message before the cut");
  console.log(JSON.stringify({ stream: counts, cut: true, unread_bytes: stream.bytesRemaining() }));
  if (failures.length > 0) {
    console.error(`${file}:\n  ` + failures.join("\n  "));
    process.exit(1);
  }
  process.exit(0);
}
check(stream.done(), "the stream reader did not reach the trailing magic");

// 2. The data section's CRC: every byte from the leading magic up to the Data End record.
if (dataEnd && dataEnd.dataSectionCrc !== 0) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const footerStart = bytes.length - 8 - (1 + 8 + 20);
  const summaryStart = Number(view.getBigUint64(footerStart + 9, true));
  const dataEndStart = summaryStart - (1 + 8 + 4);
  const crc = crc32(bytes.subarray(0, dataEndStart));
  check(crc === dataEnd.dataSectionCrc, `data section CRC ${crc} != recorded ${dataEnd.dataSectionCrc}`);
}

// 3. Through the summary and the indexes.
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const found = { stream: counts };
try {
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  let indexed = 0;
  const topics = new Set();
  let lastTime = -1n;
  const decoder = new TextDecoder("utf-8", { fatal: true });
  const decoded = { json: 0, jpeg: 0, point_clouds: 0, points: 0 };
  for await (const message of reader.readMessages()) {
    indexed++;
    const channel = reader.channelsById.get(message.channelId);
    topics.add(channel.topic);
    if (channel.messageEncoding === "json") {
      // Every JSON message parses; the well-known schemas' bytes fields decode as they must.
      const schema = reader.schemasById.get(channel.schemaId)?.name;
      let m;
      try {
        m = JSON.parse(decoder.decode(message.data));
        decoded.json++;
      } catch (error) {
        failures.push(`${channel.topic} at ${message.logTime}: not JSON (${error.message})`);
        continue;
      }
      if (schema === "foxglove.CompressedImage") {
        const image = Buffer.from(m.data, "base64");
        const jpeg = m.format === "jpeg" && image.length > 4 && image[0] === 0xff && image[1] === 0xd8 &&
                     image[image.length - 2] === 0xff && image[image.length - 1] === 0xd9;
        check(jpeg, `${channel.topic} at ${message.logTime}: not a whole JPEG`);
        if (jpeg) decoded.jpeg++;
      } else if (schema === "foxglove.PointCloud") {
        const data = Buffer.from(m.data, "base64");
        const sizes = { 1: 1, 2: 1, 3: 2, 4: 2, 5: 4, 6: 4, 7: 4, 8: 8 };  // foxglove.NumericType
        const fieldsFit = m.fields.every((f) => sizes[f.type] !== undefined && f.offset + sizes[f.type] <= m.point_stride);
        check(m.point_stride > 0 && data.length % m.point_stride === 0 && fieldsFit,
              `${channel.topic} at ${message.logTime}: ${data.length} bytes are not whole points of ${m.point_stride}`);
        decoded.point_clouds++;
        decoded.points += data.length / m.point_stride;
      }
    }
    check(message.logTime >= lastTime, "indexed messages out of time order");
    lastTime = message.logTime;
  }
  let attachments = 0;
  for await (const _ of reader.readAttachments()) attachments++;
  let metadata = 0;
  for await (const _ of reader.readMetadata()) metadata++;
  found.decoded = decoded;
  found.indexed = { messages: indexed, attachments, metadata, chunks: reader.chunkIndexes.length,
                    topics: [...topics].sort(), statistics_messages: Number(reader.statistics?.messageCount ?? -1) };
  check(indexed === streamMessages, `indexed reader found ${indexed} messages, stream reader ${streamMessages}`);
  check(reader.statistics !== undefined, "no Statistics record");
  check(Number(reader.statistics?.messageCount) === indexed, "Statistics' message count disagrees");
  check(reader.chunkIndexes.length === (counts.Chunk ?? 0), "a chunk without a Chunk Index");
  if (expected.messages !== undefined) check(indexed === expected.messages, `${indexed} messages, expected ${expected.messages}`);
  if (expected.attachments !== undefined) check(attachments === expected.attachments, `${attachments} attachments, expected ${expected.attachments}`);
  if (expected.metadata !== undefined) check(metadata === expected.metadata, `${metadata} metadata records, expected ${expected.metadata}`);
  for (const t of expected.topics) check(topics.has(t), `no message on ${t}`);
  if (expected.jpeg !== undefined) check(decoded.jpeg >= expected.jpeg, `${decoded.jpeg} JPEG stills, expected at least ${expected.jpeg}`);
} catch (error) {
  failures.push(`indexed reader: ${error.message}`);
}

console.log(JSON.stringify(found));
if (failures.length > 0) {
  console.error(`${file}:\n  ` + failures.join("\n  "));
  process.exit(1);
}
