// An independent reader's view of a results folder's MCAP files (echelon record --mcap), checked
// against the folder's trajectory.csv. The reader is Foxglove's own (@mcap/core, with fzstd for
// the chunks), the CDR is decoded from the file's OMG IDL schema by Foxglove's decoder
// (@foxglove/omgidl-parser and -serialization), and the Foxglove channels are validated against
// Foxglove's published JSON schemas (@foxglove/schemas). Nothing of echelon's own code reads
// the file here.
//
// usage: node check_mcap.mjs RESULTS_DIR [--parts] [--expect-status TEXT]...
//   one file (run.mcap): it holds exactly the CSV's ticks;
//   --parts: a recorder was killed and restarted (run.1.mcap, ..., run.mcap): every file is
//   whole and indexed, no tick is in two of them, and every tick they hold is the CSV's;
//   --expect-status TEXT: some formation_status answer's reason contains TEXT (the operator's
//   requests and the manager's answers were recorded and decode).
// Prints a JSON summary (counts and bytes per topic) on success; exits 1 naming what is wrong.
import { readFile, readdir, stat } from "node:fs/promises";
import path from "node:path";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import { decompress } from "fzstd";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { FrameTransforms, SceneUpdate } from "@foxglove/schemas/jsonschema.js";
import Ajv from "ajv";

const [dir, ...flags] = process.argv.slice(2);
const parts = flags.includes("--parts");
const expectStatus = flags.flatMap((f, i) => (flags[i - 1] === "--expect-status" ? [f] : []));
const reasons = [];
const problems = [];
const fail = (what) => {
  problems.push(what);
  if (problems.length > 20) finish();
};
function finish() {
  if (problems.length) {
    for (const p of problems.slice(0, 20)) console.error(`check_mcap: ${p}`);
    process.exit(1);
  }
}

const zstd = { zstd: (buf, size) => decompress(buf, new Uint8Array(Number(size))) };
const expectedChannels = {
  "echelon/world_state": ["echelon::msg::WorldState", "omgidl", "cdr"],
  "echelon/wheel_torque": ["echelon::msg::WheelTorque", "omgidl", "cdr"],
  "echelon/robot_pose": ["echelon::msg::RobotPose", "omgidl", "cdr"],
  "echelon/formation_plan": ["echelon::msg::FormationPlan", "omgidl", "cdr"],
  "echelon/formation_request": ["echelon::msg::FormationRequest", "omgidl", "cdr"],
  "echelon/formation_status": ["echelon::msg::FormationStatus", "omgidl", "cdr"],
  "echelon/link_status": ["echelon::msg::LinkStatus", "omgidl", "cdr"],
  "echelon/net_request": ["echelon::msg::NetRequest", "omgidl", "cdr"],
  "echelon/net_status": ["echelon::msg::NetStatus", "omgidl", "cdr"],
  "/tf": ["foxglove.FrameTransforms", "jsonschema", "json"],
  "/fleet": ["foxglove.SceneUpdate", "jsonschema", "json"],
  "/echelon/trajectory": ["echelon.TrajectoryTick", "jsonschema", "json"],
};

// The CSV, as text and as numbers: the MCAP's rows must be the same doubles.
const csvText = await readFile(path.join(dir, "trajectory.csv"), "utf8");
const [headerLine, ...lines] = csvText.trimEnd().split("\n");
const header = headerLine.split(",");
const csv = new Map(); // tick -> Map(robot -> row object)
for (const line of lines) {
  const cells = line.split(",");
  const row = Object.fromEntries(header.map((h, i) => [h, Number(cells[i])]));
  if (!csv.has(row.tick)) csv.set(row.tick, new Map());
  csv.get(row.tick).set(row.robot, row);
}
const scenario = await readFile(path.join(dir, "scenario.yaml"), "utf8");
const period = Number(/control_period_s:\s*([0-9.eE+-]+)/.exec(scenario)[1]);
const sceneEvery = Math.max(1, Math.round(0.1 / period));
const ns = (t) => BigInt(Math.round(t * 1e9));

const ajv = new Ajv({ strict: false, allErrors: false });
const validScene = ajv.compile(SceneUpdate);
const validTf = ajv.compile(FrameTransforms);

async function openIndexed(file) {
  const bytes = await readFile(file);
  const readable = {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers: zstd });
  return { bytes, reader };
}

const files = (await readdir(dir)).filter((f) => /^run(\.\d+)?\.mcap$/.test(f)).sort();
if (files.length === 0) fail(`no run.mcap in ${dir}`);
if (!parts && files.length !== 1) fail(`expected one MCAP file, found ${files.join(", ")}`);
const seenTicks = new Set();
const summary = { files: {}, csv_bytes: (await stat(path.join(dir, "trajectory.csv"))).size };

for (const name of files) {
  const file = path.join(dir, name);
  const { bytes, reader } = await openIndexed(file);
  const where = (m) => `${name}: ${m}`;
  // The data section's CRC (the indexed reader checks the summary's and the chunks').
  if (reader.dataSectionCrc !== undefined &&
      crc32(bytes.subarray(0, Number(reader.dataEndOffset))) !== reader.dataSectionCrc)
    fail(where("the data section's CRC does not match"));
  // Schemas and channels.
  const byTopic = {};
  for (const ch of reader.channelsById.values()) {
    const sc = reader.schemasById.get(ch.schemaId);
    const want = expectedChannels[ch.topic];
    if (!want) fail(where(`unexpected channel ${ch.topic}`));
    else if (sc.name !== want[0] || sc.encoding !== want[1] || ch.messageEncoding !== want[2])
      fail(where(`${ch.topic}: schema ${sc.name} (${sc.encoding}), messages ${ch.messageEncoding}`));
    byTopic[ch.topic] = ch;
  }
  for (const topic of Object.keys(expectedChannels))
    if (!byTopic[topic]) fail(where(`no channel ${topic}`));
  const decoders = new Map();
  for (const [id, ch] of reader.channelsById) {
    const sc = reader.schemasById.get(ch.schemaId);
    if (sc.encoding === "omgidl")
      decoders.set(id, new MessageReader(sc.name, parseIDL(new TextDecoder().decode(sc.data))));
  }
  const meta = [];
  for await (const m of reader.readMetadata({ name: "echelon.run" })) meta.push(m);
  if (meta.length !== 1 || !meta[0].metadata.get("mode")) fail(where("no echelon.run metadata"));

  // Every message, in log-time order, as the index gives them.
  const counts = {}, bytesPer = {};
  for (const ch of reader.channelsById.values()) counts[ch.topic] = 0;  // every channel, even empty
  let first, last, total = 0;
  const ticks = new Set(), tfTicks = new Set(), trajTicks = new Set(), sceneTicks = new Set();
  let torques = 0, plans = 0, lastEpoch = 0;
  for await (const m of reader.readMessages()) {
    const topic = reader.channelsById.get(m.channelId).topic;
    counts[topic] = (counts[topic] ?? 0) + 1;
    bytesPer[topic] = (bytesPer[topic] ?? 0) + m.data.byteLength;
    total++;
    if (first === undefined || m.logTime < first) first = m.logTime;
    if (last === undefined || m.logTime > last) last = m.logTime;
    const dec = decoders.get(m.channelId);
    const msg = dec ? dec.readMessage(m.data) : JSON.parse(new TextDecoder().decode(m.data));
    if (topic === "echelon/world_state") {
      const tick = Number(msg.tick);
      ticks.add(tick);
      if (m.logTime !== ns(msg.t)) fail(where(`world tick ${tick}: log time ${m.logTime} for t = ${msg.t}`));
      const rows = csv.get(tick);
      if (!rows) { fail(where(`world tick ${tick} is not in trajectory.csv`)); continue; }
      if (msg.robots.length !== rows.size) fail(where(`world tick ${tick}: ${msg.robots.length} robots, CSV ${rows.size}`));
      for (const r of msg.robots) {
        const c = rows.get(r.robot_id);
        if (!c || c.x !== r.x || c.y !== r.y || c.phi !== r.phi)
          fail(where(`world tick ${tick} robot ${r.robot_id}: (${r.x}, ${r.y}, ${r.phi}) against the CSV's`));
      }
    } else if (topic === "echelon/wheel_torque") {
      torques++;
      const c = csv.get(Number(msg.tick))?.get(msg.robot_id);
      if (!c || c.tau_l !== msg.tau_l || c.tau_r !== msg.tau_r)
        fail(where(`torque of robot ${msg.robot_id} at tick ${msg.tick} is not the CSV's`));
    } else if (topic === "echelon/formation_plan") {
      plans++;
      if (msg.epoch <= lastEpoch) fail(where(`plan epochs not increasing: ${msg.epoch} after ${lastEpoch}`));
      lastEpoch = msg.epoch;
    } else if (topic === "echelon/formation_status") {
      reasons.push(msg.reason);
    } else if (topic === "/echelon/trajectory") {
      trajTicks.add(msg.tick);
      const rows = csv.get(msg.tick);
      if (!rows || rows.size !== msg.robots.length) { fail(where(`trajectory tick ${msg.tick}: rows differ`)); continue; }
      for (const r of msg.robots) {
        const c = rows.get(r.robot);
        for (const h of header)
          if (h !== "tick" && h !== "t" && !(c && (c[h] === r[h] || (h === "robot" && c.robot === r.robot))))
            fail(where(`trajectory tick ${msg.tick} robot ${r.robot}: ${h} = ${r[h]}, CSV ${c?.[h]}`));
      }
    } else if (topic === "/tf") {
      if (!validTf(msg)) fail(where(`/tf is not a foxglove.FrameTransforms: ${ajv.errorsText(validTf.errors)}`));
      tfTicks.add(Math.round(Number(m.logTime) / (period * 1e9)));
    } else if (topic === "/fleet") {
      if (!validScene(msg)) fail(where(`/fleet is not a foxglove.SceneUpdate: ${ajv.errorsText(validScene.errors)}`));
      sceneTicks.add(Math.round(Number(m.logTime) / (period * 1e9)));
    }
  }
  // The summary's statistics against what was read.
  const st = reader.statistics;
  if (!st) fail(where("no statistics"));
  else {
    if (st.messageCount !== BigInt(total)) fail(where(`statistics: ${st.messageCount} messages, read ${total}`));
    for (const [id, n] of st.channelMessageCounts) {
      const topic = reader.channelsById.get(id).topic;
      if (BigInt(counts[topic] ?? 0) !== n) fail(where(`statistics: ${topic} ${n}, read ${counts[topic] ?? 0}`));
    }
    if (total && (st.messageStartTime !== first || st.messageEndTime !== last))
      fail(where(`statistics: time range ${st.messageStartTime}-${st.messageEndTime}, read ${first}-${last}`));
  }
  // The same file read front to back (no index), as a tool streaming it does.
  const stream = new McapStreamReader({ decompressHandlers: zstd });
  stream.append(bytes);
  let streamed = 0, footer = false;
  for (let rec; (rec = stream.nextRecord()); ) {
    if (rec.type === "Message") streamed++;
    if (rec.type === "Footer") footer = true;
  }
  if (!footer || streamed !== total) fail(where(`streamed ${streamed} messages${footer ? "" : " and no footer"}, indexed ${total}`));

  // What the ticks must be: each tick once, with its Foxglove messages.
  for (const t of ticks) {
    if (seenTicks.has(t)) fail(where(`tick ${t} is in two files`));
    seenTicks.add(t);
    if (!tfTicks.has(t) || !trajTicks.has(t)) fail(where(`tick ${t} has no /tf or /echelon/trajectory`));
    if (t % sceneEvery === 0 && !sceneTicks.has(t)) fail(where(`tick ${t} has no /fleet scene`));
  }
  if (trajTicks.size !== ticks.size || tfTicks.size !== ticks.size)
    fail(where(`${ticks.size} world ticks, ${trajTicks.size} trajectory, ${tfTicks.size} /tf`));
  if (ticks.size === 0) fail(where("no tick recorded"));
  if (plans === 0) fail(where("no formation plan"));
  let expectTorques = 0;
  for (const t of ticks) for (const r of csv.get(t)?.values() ?? []) if (r.status !== 255) expectTorques++;
  if (torques !== expectTorques) fail(where(`${torques} torques, the CSV's ticks have ${expectTorques}`));
  summary.files[name] = {
    bytes: bytes.byteLength, messages: total, chunks: reader.chunkIndexes.length,
    ticks: ticks.size, first_tick: Math.min(...ticks), last_tick: Math.max(...ticks),
    counts, payload_bytes: bytesPer,
  };
}
for (const text of expectStatus)
  if (!reasons.some((r) => r.includes(text)))
    fail(`no formation_status answer says "${text}" (${reasons.length} answers: ${JSON.stringify(reasons.slice(0, 6))})`);
if (!parts) {
  for (const t of csv.keys()) if (!seenTicks.has(t)) { fail(`tick ${t} of the CSV is not in run.mcap`); break; }
}
finish();
console.log(JSON.stringify(summary, null, 1));
