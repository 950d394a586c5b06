// Reads a run's run.mcap with the ecosystem's own libraries and checks it against the run's CSV
// files: @mcap/core's indexed reader (the summary's and every chunk's CRC), the data section's
// CRC, every omgidl message decoded by @foxglove/omgidl-serialization with the schema the file
// carries, the robots' states equal to steps.csv, the world's status and the metrics channel
// equal to metrics.csv, the commands that reached the world equal to what it applied (steps.csv's
// next row), the scene and frames at every step, the log's last word the summary's outcome.
//
// node check_recording.mjs RUN_DIR [--stamps zero|kept] [--from-csv]
// --from-csv: a file erc-mcap made from the CSV files: every robot's state at every step it was
// not braked by the world's watchdog (/erc/state) instead of the world's sensors and status.
// Exits 0 and prints one line of counts, or 1 with what differs.
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { crc32 } from "@foxglove/crc";
import { McapIndexedReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const args = process.argv.slice(2);
let dir = args.shift();
let stamps = "zero", fromCsv = false;
while (args.length > 0) {
  const a = args.shift();
  if (a === "--stamps" && ["zero", "kept"].includes(args[0])) stamps = args.shift();
  else if (a === "--from-csv") fromCsv = true;
  else dir = undefined;
}
if (!dir) {
  console.error("usage: node check_recording.mjs RUN_DIR [--stamps zero|kept] [--from-csv]");
  process.exit(2);
}

function fail(message) {
  console.error(`FAIL: ${dir}/run.mcap: ${message}`);
  process.exit(1);
}
function check(condition, message) {
  if (!condition) fail(message);
}

// CSV files as the runtime writes them: a header line, fields without quotes but the obstacle's
// name (quoted when it holds a comma or a quote).
function readCsv(path) {
  const lines = readFileSync(path, "utf8").trimEnd().split("\n");
  const names = lines[0].split(",");
  return lines.slice(1).map((line) => {
    const fields = [];
    let i = 0;
    while (i <= line.length) {
      if (line[i] === '"') {
        let value = "";
        i++;
        while (i < line.length) {
          if (line[i] === '"' && line[i + 1] === '"') { value += '"'; i += 2; continue; }
          if (line[i] === '"') { i++; break; }
          value += line[i++];
        }
        fields.push(value);
        i++;  // the comma
      } else {
        const end = line.indexOf(",", i) < 0 ? line.length : line.indexOf(",", i);
        fields.push(line.slice(i, end));
        i = end + 1;
      }
    }
    return Object.fromEntries(names.map((n, k) => [n, fields[k]]));
  });
}
// A number as the CSV files write it (17 significant digits, "null" when not finite).
const num = (text) => (text === "null" ? null : Number(text));
const same = (a, b) => (a === null || b === null ? a === b : a === b || (Number.isNaN(a) && Number.isNaN(b)));
const finiteOrNull = (x) => (Number.isFinite(x) ? x : null);

const bytes = readFileSync(join(dir, "run.mcap"));
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
// Initialize reads the footer, the summary (its CRC checked) and the chunk indexes.
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers: await loadDecompressHandlers() });

check(reader.header.library === "erc", `header library ${reader.header.library}`);
check(reader.chunkIndexes.length > 0, "no chunk indexes");
check(reader.statistics !== undefined, "no statistics");
check(reader.footer.summaryCrc !== 0, "the summary has no CRC");
// The data section's CRC: everything before the data end record (opcode 0x0f, 13 bytes).
const dataEnd = Number(reader.footer.summaryStart) - 13;
check(bytes[dataEnd] === 0x0f, "no data end record before the summary");
check(reader.dataSectionCrc !== undefined, "the data section has no CRC");
check(crc32(bytes.subarray(0, dataEnd)) === reader.dataSectionCrc, "the data section's CRC is wrong");
for (const chunk of reader.chunkIndexes) {
  check(chunk.compression === "zstd", `a chunk compressed with "${chunk.compression}"`);
}

const steps = readCsv(join(dir, "steps.csv"));
const metrics = readCsv(join(dir, "metrics.csv"));
const summary = JSON.parse(readFileSync(join(dir, "summary.json"), "utf8"));
const lastStep = Number(steps[steps.length - 1].step);
const rowOf = new Map(steps.map((r) => [`${r.robot}/${r.step}`, r]));
const robots = [...new Set(steps.map((r) => Number(r.robot)))];

const readers = new Map();  // schema id -> MessageReader
function decoderOf(channel) {
  const schema = reader.schemasById.get(channel.schemaId);
  if (!readers.has(schema.id)) {
    check(schema.encoding === "omgidl", `schema ${schema.name} has encoding ${schema.encoding}`);
    readers.set(schema.id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
  }
  return readers.get(schema.id);
}

const counts = { sensors: 0, status: 0, state: 0, command: 0, links: 0, rejected: 0, scene: 0, contacts: 0, scan: 0, frames: 0, metrics: 0, log: 0 };
const commandsSeen = new Set();
const stepAt = new Map(metrics.map((r) => [BigInt(Math.round(Number(r.t_s) * 1e9)), Number(r.step)]));  // log time -> step
const modes = ["formation", "tailgating", "none"];
const sensorsSeen = new Set();
let mapSeen = false;
let lastLog;
let previousLogTime = -1n;
// Every message, in log-time order; every chunk's CRC checked as it is read.
for await (const message of reader.readMessages({ validateCrcs: true })) {
  check(message.logTime >= previousLogTime, "messages out of log-time order");
  previousLogTime = message.logTime;
  const channel = reader.channelsById.get(message.channelId);
  const topic = channel.topic;
  if (channel.messageEncoding === "cdr") {
    const m = decoderOf(channel).readMessage(message.data);
    const step = m.header.step;
    const t = metrics[step] === undefined ? NaN : Math.round(Number(metrics[step].t_s) * 1e9);
    if (["/erc/command", "/erc/links", "/erc/rejected"].includes(topic)) {
      // What came to the world is logged when it came: at its step or later.
      check(!Number.isNaN(t) && message.logTime >= BigInt(t), `${topic} step ${step}: log time ${message.logTime} ns, before its step`);
    } else {
      check(message.logTime === BigInt(Number.isNaN(t) ? -1 : t), `${topic} step ${step}: log time ${message.logTime} ns, not the step's`);
    }
    if (stamps === "zero") {
      check(m.header.incarnation === 0n && m.header.seq === 0n && m.header.stamp_ns === 0n,
            `${topic} step ${step}: header stamps not 0 in a lockstep recording`);
    } else {
      check(m.header.incarnation !== 0n && m.header.stamp_ns > 0n, `${topic} step ${step}: header stamps missing`);
    }
    if (topic.startsWith("/erc/sensors/")) {
      const id = Number(topic.slice("/erc/sensors/".length));
      check(m.robot_id === id, `${topic}: a message of robot ${m.robot_id}`);
      const row = rowOf.get(`${id}/${step}`);
      check(row !== undefined, `${topic}: step ${step} is not in steps.csv`);
      for (const [field, axis] of [["position", "x"], ["position", "y"], ["position", "z"], ["velocity", "x"], ["velocity", "y"], ["velocity", "z"]]) {
        const column = (field === "position" ? "p" : "v") + axis;
        check(same(m[field][axis], num(row[column])),
              `${topic} step ${step}: ${field}.${axis} ${m[field][axis]}, steps.csv has ${row[column]}`);
      }
      check(!sensorsSeen.has(`${id}/${step}`), `${topic}: step ${step} twice`);
      sensorsSeen.add(`${id}/${step}`);
      counts.sensors++;
    } else if (topic === "/erc/state") {
      const row = rowOf.get(`${m.robot_id}/${step}`);
      check(row !== undefined && row.mode !== "braking", `/erc/state: robot ${m.robot_id} step ${step} is no agent's row of steps.csv`);
      for (const [field, column] of [["x", "px"], ["y", "py"], ["z", "pz"]]) {
        check(same(m.position[field], num(row[column])), `/erc/state robot ${m.robot_id} step ${step}: position.${field}`);
      }
      for (const [field, column] of [["x", "vx"], ["y", "vy"], ["z", "vz"]]) {
        check(same(m.velocity[field], num(row[column])), `/erc/state robot ${m.robot_id} step ${step}: velocity.${field}`);
      }
      check(same(m.kappa, num(row.kappa)) && m.leader === Number(row.leader) && modes[m.mode] === row.mode,
            `/erc/state robot ${m.robot_id} step ${step}: mode, kappa or leader differ from steps.csv`);
      counts.state++;
    } else if (topic === "/erc/command") {
      check(robots.includes(m.robot_id), `/erc/command: a command of robot ${m.robot_id}, which is not in steps.csv`);
      if (stamps === "zero") {
        // Simulated time: each command once, logged at the step whose integration first applied
        // it, so steps.csv's next row has it (unless the world's watchdog braked the robot).
        const key = `${m.robot_id}/${step}`;
        check(!commandsSeen.has(key), `/erc/command: robot ${m.robot_id}'s command of step ${step} twice`);
        commandsSeen.add(key);
        const applied = stepAt.get(message.logTime) + 1;
        const row = rowOf.get(`${m.robot_id}/${applied}`);
        check(row !== undefined, `/erc/command robot ${m.robot_id} step ${step}: no row for step ${applied} in steps.csv`);
        if (row.mode !== "braking") {
          for (const [field, column] of [["x", "ux"], ["y", "uy"], ["z", "uz"]]) {
            check(same(m.acceleration[field], num(row[column])), `/erc/command robot ${m.robot_id} step ${step}: acceleration.${field} ${m.acceleration[field]}, steps.csv step ${applied} has ${row[column]}`);
          }
          check(same(m.kappa, num(row.kappa)) && m.leader === Number(row.leader) && modes[m.mode] === row.mode,
                `/erc/command robot ${m.robot_id} step ${step}: mode, kappa or leader differ from steps.csv step ${applied}`);
        }
      }
      counts.command++;
    } else if (topic === "/erc/links" || topic === "/erc/rejected") {
      // An agent's report, in a realtime recording only (in simulated time the reports go on
      // wall-clock time; their counts are in the log).
      check(stamps === "kept", `${topic} in a recording in simulated time`);
      check(robots.includes(m.receiver), `${topic}: a report of robot ${m.receiver}, which is not in steps.csv`);
      if (topic === "/erc/links") {
        for (const e of m.links) check(e.delivered <= e.sent + e.duplicated, `/erc/links robot ${m.receiver}: ${e.delivered} delivered of ${e.sent} sent`);
        counts.links++;
      } else {
        counts.rejected++;
      }
    } else if (topic === "/erc/world_status") {
      const row = metrics[step];
      check(row !== undefined && Number(row.step) === step, `/erc/world_status: step ${step} is not in metrics.csv`);
      check(same(m.order_polarization, num(row.order_polarization)), `/erc/world_status step ${step}: order ${m.order_polarization}, metrics.csv has ${row.order_polarization}`);
      check(same(finiteOrNull(m.min_robot_distance_m), num(row.min_robot_distance_m)), `/erc/world_status step ${step}: closest pair ${m.min_robot_distance_m}, metrics.csv has ${row.min_robot_distance_m}`);
      check(m.robots_expected === robots.length, `/erc/world_status: ${m.robots_expected} robots expected`);
      counts.status++;
    } else {
      fail(`unexpected cdr channel ${topic}`);
    }
    continue;
  }
  check(channel.messageEncoding === "json", `${topic}: message encoding ${channel.messageEncoding}`);
  const m = JSON.parse(new TextDecoder().decode(message.data));
  const schema = reader.schemasById.get(channel.schemaId);
  check(schema.encoding === "jsonschema", `${topic}: schema encoding ${schema.encoding}`);
  if (topic === "/erc/scene") {
    check(schema.name === "foxglove.SceneUpdate", `/erc/scene: schema ${schema.name}`);
    if (m.entities.length === 1 && m.entities[0].id === "map") {
      mapSeen = true;
    } else if (m.entities.length === 1 && m.entities[0].id.startsWith("contact_")) {
      check(m.entities[0].lines.length === 1, `/erc/scene: ${m.entities[0].id} has no ring`);
      counts.contacts++;
    } else {
      check(m.entities.length === robots.length, `/erc/scene: ${m.entities.length} entities for ${robots.length} robots`);
      for (const e of m.entities) check(e.spheres.length === 1, `/erc/scene: ${e.id} has no body`);
      counts.scene++;
    }
  } else if (topic === "/erc/scan") {
    check(schema.name === "foxglove.PointCloud", `/erc/scan: schema ${schema.name}`);
    const data = Buffer.from(m.data, "base64");
    check(m.point_stride === 12 && data.length % 12 === 0, `/erc/scan: ${data.length} bytes of points`);
    for (let i = 0; i < data.length; i += 4) check(Number.isFinite(data.readFloatLE(i)), "/erc/scan: a point is not finite");
    counts.scan++;
  } else if (topic === "/erc/frames") {
    check(schema.name === "foxglove.FrameTransforms", `/erc/frames: schema ${schema.name}`);
    check(m.transforms.length === robots.length, `/erc/frames: ${m.transforms.length} transforms`);
    counts.frames++;
  } else if (topic === "/erc/metrics") {
    const row = metrics[m.step];
    check(row !== undefined, `/erc/metrics: step ${m.step} is not in metrics.csv`);
    for (const key of Object.keys(row)) {
      const expected = key === "nearest_obstacle" ? row[key] : num(row[key]);
      check(same(m[key], expected), `/erc/metrics step ${m.step}: ${key} ${m[key]}, metrics.csv has ${row[key]}`);
    }
    counts.metrics++;
  } else if (topic === "/erc/log") {
    check(schema.name === "foxglove.Log", `/erc/log: schema ${schema.name}`);
    lastLog = m;
    counts.log++;
  } else {
    fail(`unexpected channel ${topic}`);
  }
}

if (fromCsv) {
  const agentRows = steps.filter((r) => r.mode !== "braking").length;
  check(counts.state === agentRows && counts.sensors === 0 && counts.status === 0,
        `${counts.state} states for ${agentRows} rows an agent decided, ${counts.sensors} sensors, ${counts.status} status`);
} else {
  // Every robot's sensors at every step but the last (the run ended there, nothing more was sent).
  check(counts.sensors === robots.length * lastStep, `${counts.sensors} sensors messages for ${robots.length} robots and ${lastStep} steps`);
  check(counts.status === lastStep + 1, `${counts.status} status messages for ${lastStep + 1} steps`);
  check(counts.state === 0, `${counts.state} states in a recording of the world's messages`);
  // At least the start's command of every robot (the handshake always arrives).
  check(counts.command >= robots.length, `${counts.command} commands for ${robots.length} robots`);
}
check(mapSeen, "/erc/scene has no map");
if (!fromCsv) {
  // A scan at every step the robots sensed, a ring at every contact the summary has.
  check(counts.scan === lastStep, `${counts.scan} scans for ${lastStep} steps`);
  check(counts.contacts === summary.collisions.length, `${counts.contacts} contact markers, summary.json has ${summary.collisions.length} contacts`);
}
check(counts.scene === metrics.length && counts.frames === metrics.length && counts.metrics === metrics.length,
      `scene ${counts.scene}, frames ${counts.frames}, metrics ${counts.metrics} for ${metrics.length} steps`);
check(lastLog !== undefined && lastLog.message.startsWith(`the run ended: ${summary.outcome}`),
      `the log ends with "${lastLog?.message}", summary.json says ${summary.outcome}`);
const statistics = reader.statistics;
check(Number(statistics.messageCount) === Object.values(counts).reduce((a, b) => a + b, 0) + 1,
      `statistics count ${statistics.messageCount} messages`);
console.log(`${dir}/run.mcap: ${statistics.messageCount} messages in ${reader.chunkIndexes.length} chunks, every CRC right; ` +
            (fromCsv ? `${counts.state} states` : `${counts.sensors} sensors, ${counts.status} status, ${counts.command} command, ` +
                                                  `${counts.links} link report and ${counts.rejected} refusal report messages`) +
            ` decoded from the file's omgidl schemas equal steps.csv and metrics.csv; ` +
            `scene, frames and metrics at ${metrics.length} steps; ${counts.log} log entries`);
