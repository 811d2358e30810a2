// SPDX-License-Identifier: Apache-2.0
// Reads MCAP files with Foxglove's own reader (@mcap/core, zstd through
// fzstd) as a check on driftlab's writer: the indexed reader (footer,
// summary, chunk and message indexes) and the stream reader (every record,
// every CRC) must both take the file, and agree on each topic's count; and
// every message of a ros2msg channel decodes with Foxglove's CDR reader
// (@foxglove/rosmsg2-serialization) from the channel's own schema.
// Prints one line a file: "FILE topic=count ..." (topics sorted), then
// "FIRST topic json" for each topic's first message.
// Usage: node mcap_independent_check.mjs FILE...
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress as zstd } from "fzstd";
import { open, readFile } from "node:fs/promises";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const decompressHandlers = { zstd: (data, size) => zstd(data, new Uint8Array(Number(size))) };

for (const path of process.argv.slice(2)) {
  const file = await open(path, "r");
  const readable = {
    size: async () => BigInt((await file.stat()).size),
    read: async (offset, size) => {
      const buffer = new Uint8Array(Number(size));
      await file.read(buffer, 0, Number(size), Number(offset));
      return buffer;
    },
  };
  const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const counts = new Map();
  const readers = new Map(), first = new Map();
  for (const [id, channel] of indexed.channelsById) {
    const schema = indexed.schemasById.get(channel.schemaId);
    if (schema?.encoding === "ros2msg") {
      readers.set(id, new MessageReader(parse(new TextDecoder().decode(schema.data), { ros2: true })));
    }
  }
  for await (const message of indexed.readMessages()) {
    const topic = indexed.channelsById.get(message.channelId).topic;
    counts.set(topic, (counts.get(topic) ?? 0) + 1);
    const reader = readers.get(message.channelId);
    if (reader) {
      const decoded = reader.readMessage(message.data);
      if (!first.has(topic)) first.set(topic, decoded);
    }
  }
  await file.close();
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(await readFile(path));
  const streamed = new Map();
  const channels = new Map();
  for (let record; (record = stream.nextRecord()); ) {
    if (record.type === "Channel") channels.set(record.id, record.topic);
    if (record.type === "Message") streamed.set(channels.get(record.channelId), (streamed.get(channels.get(record.channelId)) ?? 0) + 1);
  }
  if (!stream.done()) throw new Error(`${path}: the stream reader did not reach the end`);
  const line = [...counts.keys()].sort().map((t) => `${t}=${counts.get(t)}`);
  const streamedLine = [...streamed.keys()].sort().map((t) => `${t}=${streamed.get(t)}`);
  if (line.join(" ") !== streamedLine.join(" ")) throw new Error(`${path}: indexed ${line} against streamed ${streamedLine}`);
  console.log(`${path} ${line.join(" ")}`);
  const replacer = (key, value) => (typeof value === "bigint" ? Number(value) : ArrayBuffer.isView(value) ? Array.from(value).slice(0, 4) : value);
  for (const topic of [...first.keys()].sort()) {
    if (topic !== "/driftlab/scenario") console.log(`FIRST ${topic} ${JSON.stringify(first.get(topic), replacer)}`);
  }
  // Each channel's offered QoS as `ros2 bag play` takes it: its durability (1 transient local, 2 volatile).
  for (const channel of [...indexed.channelsById.values()].sort((a, b) => (a.topic < b.topic ? -1 : 1))) {
    const qos = channel.metadata.get("offered_qos_profiles") ?? "";
    console.log(`QOS ${channel.topic} durability=${/durability: (\d)/.exec(qos)?.[1] ?? "none"} reliability=${/reliability: (\d)/.exec(qos)?.[1] ?? "none"}`);
  }
}
