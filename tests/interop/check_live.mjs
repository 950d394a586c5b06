// Watches a live swarm through erc-monitor --foxglove with Foxglove's own client library
// (@foxglove/ws-protocol over `ws`): subscribes to every advertised channel, decodes the cdr
// channels with the advertised omgidl schemas (@foxglove/omgidl-serialization) and the json ones
// as JSON, and checks that the scene (the map and every robot) and every robot's state arrive
// within 2 s of subscribing. Then it counts the states and the simulated time it receives for
// SECONDS alone, and for SECONDS more while a second client that subscribed to everything never
// reads: the first must see (almost) the same rates.
//
// node check_live.mjs URL ROBOTS [SECONDS]
// Exits 0 and prints what it measured, or 1 with what went wrong.
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const { FoxgloveClient } = wsProtocol;  // a CommonJS module

const [url, robotsArg, secondsArg] = process.argv.slice(2);
const robots = Number(robotsArg);
const seconds = Number(secondsArg ?? 5);
if (!url || !(robots > 0) || !(seconds > 0)) {
  console.error("usage: node check_live.mjs URL ROBOTS [SECONDS]");
  process.exit(2);
}
function fail(message) {
  console.error(`FAIL: ${url}: ${message}`);
  process.exit(1);
}
const sleep = (s) => new Promise((resolve) => setTimeout(resolve, s * 1000));
const now = () => performance.now() / 1000;

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const channels = new Map();  // subscription id -> { channel, decode }
let subscribedAt;
let mapAt, sceneAt, allStatesAt;
const statesOf = new Set();
let states = 0, messages = 0, lastTimeNs = 0n, serverInfo;
client.on("error", (e) => fail(`client error: ${e.message ?? e}`));
client.on("close", () => {});
client.on("serverInfo", (info) => { serverInfo = info; });
client.on("time", ({ timestamp }) => { lastTimeNs = timestamp; });
client.on("advertise", (advertised) => {
  for (const channel of advertised) {
    let decode;
    if (channel.encoding === "cdr") {
      if (channel.schemaEncoding !== "omgidl") fail(`${channel.topic}: schema encoding ${channel.schemaEncoding}`);
      const reader = new MessageReader(channel.schemaName, parseIDL(channel.schema));
      decode = (data) => reader.readMessage(data);
    } else if (channel.encoding === "json") {
      decode = (data) => JSON.parse(new TextDecoder().decode(data));
    } else {
      fail(`${channel.topic}: encoding ${channel.encoding}`);
    }
    channels.set(client.subscribe(channel.id), { channel, decode });
  }
  subscribedAt ??= now();
});
client.on("message", ({ subscriptionId, data }) => {
  const entry = channels.get(subscriptionId);
  if (!entry) fail(`a message for subscription ${subscriptionId}, which is not one of ours`);
  const m = entry.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  messages++;
  const t = now();
  if (entry.channel.topic === "/erc/state") {
    states++;
    statesOf.add(m.robot_id);
    if (statesOf.size === robots && allStatesAt === undefined) allStatesAt = t;
  } else if (entry.channel.topic === "/erc/scene") {
    if (m.entities.some((e) => e.id === "map")) mapAt ??= t;
    const bodies = m.entities.filter((e) => e.id.startsWith("robot_") && e.spheres.length === 1);
    if (bodies.length === robots) sceneAt ??= t;
  }
});

// Within 2 s of subscribing: the map, the robots in the scene, every robot's state.
const deadline = now() + 10;
while (subscribedAt === undefined && now() < deadline) await sleep(0.05);
if (subscribedAt === undefined) fail("no channels advertised within 10 s");
await sleep(2);
const within = (t) => (t === undefined ? "never" : `${(t - subscribedAt).toFixed(2)} s`);
if (mapAt === undefined || sceneAt === undefined || allStatesAt === undefined || mapAt - subscribedAt > 2 ||
    sceneAt - subscribedAt > 2 || allStatesAt - subscribedAt > 2) {
  fail(`within 2 s of subscribing: map ${within(mapAt)}, scene with ${robots} robots ${within(sceneAt)}, ` +
       `states of ${statesOf.size} of ${robots} robots (all: ${within(allStatesAt)})`);
}
console.log(`${serverInfo?.name}: ${channels.size} channels; after subscribing: map ${within(mapAt)}, ` +
            `scene with ${robots} robots ${within(sceneAt)}, every robot's state ${within(allStatesAt)}`);

// Rates over `seconds`: states per second, and simulated seconds per second.
async function rates() {
  const s0 = states, t0 = lastTimeNs, w0 = now();
  await sleep(seconds);
  const w = now() - w0;
  return { states: (states - s0) / w, sim: Number(lastTimeNs - t0) / 1e9 / w };
}
const alone = await rates();

// A second client that subscribes to everything and never reads.
const staller = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
staller.on("message", (data, binary) => {
  if (binary) return;
  const m = JSON.parse(data.toString());
  if (m.op !== "advertise") return;
  staller.send(JSON.stringify({ op: "subscribe", subscriptions: m.channels.map((c, i) => ({ id: i + 1, channelId: c.id })) }));
  setTimeout(() => staller._socket.pause(), 50);  // stops reading: the server's side must not wait for it
});
await sleep(0.5);
const stalled = await rates();
console.log(`alone: ${alone.states.toFixed(1)} states/s, ${alone.sim.toFixed(3)} simulated s/s; ` +
            `beside a client that never reads: ${stalled.states.toFixed(1)} states/s, ${stalled.sim.toFixed(3)} simulated s/s ` +
            `(${(stalled.states / alone.states).toFixed(3)}x)`);
if (!(alone.states > 0)) fail("no states while alone");
if (stalled.states < 0.9 * alone.states) fail("the client that never reads slowed the other by more than 10 %");
staller.terminate();
client.close();
process.exit(0);
