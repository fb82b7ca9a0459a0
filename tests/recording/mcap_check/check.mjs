// Independent MCAP reader for PERAL's tests: reads FILE with @mcap/core (Foxglove's TypeScript
// library) and prints one JSON line: mode, message count per topic, schema names and encodings.
//   node check.mjs FILE.mcap            indexed read (needs summary + footer), CRCs validated
//   node check.mjs FILE.mcap --stream   stream read (works on a file whose writer was killed)
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { open, readFile } from "node:fs/promises";

const [file, mode] = process.argv.slice(2);
const out = { mode: mode === "--stream" ? "stream" : "indexed", messages: 0, topics: {}, schemas: {}, profile: "" };
const count = (topic) => { out.topics[topic] = (out.topics[topic] ?? 0) + 1; out.messages++; };

try {
  if (out.mode === "indexed") {
    const fh = await open(file, "r");
    const readable = {
      size: async () => BigInt((await fh.stat()).size),
      read: async (offset, size) => {
        const buf = new Uint8Array(Number(size));
        await fh.read(buf, 0, Number(size), Number(offset));
        return buf;
      },
    };
    const reader = await McapIndexedReader.Initialize({ readable });
    out.profile = reader.header.profile;
    for (const s of reader.schemasById.values()) out.schemas[s.name] = s.encoding;
    for await (const m of reader.readMessages({ validateCrcs: true })) count(reader.channelsById.get(m.channelId).topic);
    out.statistics_messages = Number(reader.statistics?.messageCount ?? -1);
    await fh.close();
  } else {
    const reader = new McapStreamReader({ validateCrcs: true });
    reader.append(new Uint8Array(await readFile(file)));
    const channels = new Map();
    for (let r; (r = reader.nextRecord()); ) {
      if (r.type === "Header") out.profile = r.profile;
      if (r.type === "Schema") out.schemas[r.name] = r.encoding;
      if (r.type === "Channel") channels.set(r.id, r.topic);
      if (r.type === "Message") count(channels.get(r.channelId));
    }
    out.complete = reader.done();
  }
  console.log(JSON.stringify(out));
} catch (e) {
  console.log(JSON.stringify({ ...out, error: String(e?.message ?? e) }));
  process.exit(1);
}
