#!/usr/bin/env node
// A Foxglove WebSocket client built on Foxglove's own packages, none of levyswarm's code:
// @foxglove/ws-protocol's FoxgloveClient over the `ws` package, and every CDR message decoded by
// @foxglove/ros2idl-parser + @foxglove/rosmsg2-serialization from the schema its channel
// advertises. Opens one client per --client subprotocol at once, subscribes each to every
// channel, and reads until the run's /swarm/status says it finished (or --timeout). --slow adds
// a client that subscribes to all and then never reads; --bad adds clients that send bad
// input. Prints one JSON object on stdout.
//
//   node foxglove_check.js ws://127.0.0.1:8765 --client foxglove.websocket.v1 --client foxglove.sdk.v1 [--slow] [--bad] [--timeout 120]

const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const { parseRos2idl } = require("@foxglove/ros2idl-parser");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");

const args = process.argv.slice(2);
const url = args[0];
const subprotocols = [];
let slow = false, bad = false, timeoutS = 120;
for (let i = 1; i < args.length; ++i) {
  if (args[i] === "--client") subprotocols.push(args[++i]);
  else if (args[i] === "--slow") slow = true;
  else if (args[i] === "--bad") bad = true;
  else if (args[i] === "--timeout") timeoutS = Number(args[++i]);
  else { console.error(`foxglove_check: unknown argument ${args[i]}`); process.exit(2); }
}

const sleep = ms => new Promise(r => setTimeout(r, ms));
const text = new TextDecoder();

function yawOf(q) {
  return Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

function plain(v) {
  return JSON.parse(JSON.stringify(v, (k, x) => (typeof x === "bigint" ? Number(x) : x)));
}

// One well-behaved client: everything it saw.
function runClient(subprotocol) {
  return new Promise(resolve => {
    const ws = new WebSocket(url, [subprotocol]);
    const client = new FoxgloveClient({ ws });
    const out = { subprotocol, negotiated: null, server_info: null, channels: {}, statuses: [], errors: [],
                  time: { count: 0, first_ns: null, last_ns: null, monotonic: true },
                  message_time_after_clock: 0, scene_poses: [], finished: false, closed: null };
    const byChannel = new Map();  // channel id -> { channel, reader }
    const bySub = new Map();      // subscription id -> channel id
    let clock = -1n, done = false;
    const finish = () => {
      if (done) return;
      done = true;
      clearTimeout(timer);
      try { client.close(); } catch (e) { /* closed already */ }
      resolve(out);
    };
    const timer = setTimeout(() => { out.errors.push(`timed out after ${timeoutS} s`); finish(); }, timeoutS * 1000);
    ws.on("open", () => { out.negotiated = ws.protocol; });
    client.on("error", e => { if (out.errors.length < 20) out.errors.push(`client error: ${e.message}`); });
    client.on("close", e => { out.closed = e.code; finish(); });
    client.on("serverInfo", info => { out.server_info = info; });
    client.on("status", s => { out.statuses.push(s); });
    client.on("time", t => {
      out.time.count += 1;
      const ns = t.timestamp;
      if (ns < clock) out.time.monotonic = false;
      clock = ns;
      if (out.time.first_ns === null) out.time.first_ns = Number(ns);
      out.time.last_ns = Number(ns);
    });
    client.on("advertise", channels => {
      for (const ch of channels) {
        const entry = { id: ch.id, topic: ch.topic, encoding: ch.encoding, schema_name: ch.schemaName,
                        schema_encoding: ch.schemaEncoding, schema_bytes: ch.schema.length, count: 0, decoded: 0,
                        first_ns: null, last_ns: null };
        out.channels[ch.topic] = entry;
        let reader = null;
        try {
          if (ch.encoding === "cdr" && ch.schemaEncoding === "ros2idl") reader = new MessageReader(parseRos2idl(ch.schema));
          else if (ch.encoding === "json") reader = { readMessage: d => JSON.parse(text.decode(d)) };
        } catch (e) {
          out.errors.push(`${ch.topic}: schema does not parse: ${e.message}`);
        }
        byChannel.set(ch.id, { entry, reader });
        bySub.set(client.subscribe(ch.id), ch.id);
      }
    });
    client.on("message", ({ subscriptionId, timestamp, data }) => {
      const c = byChannel.get(bySub.get(subscriptionId));
      if (!c) { out.errors.push(`message for unknown subscription ${subscriptionId}`); return; }
      const e = c.entry;
      e.count += 1;
      if (e.first_ns === null) e.first_ns = Number(timestamp);
      e.last_ns = Number(timestamp);
      if (timestamp > clock && clock >= 0n) out.message_time_after_clock += 1;
      if (!c.reader) return;
      let v;
      try {
        v = c.reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
        e.decoded += 1;
      } catch (err) {
        if (out.errors.length < 20) out.errors.push(`${e.topic}: message does not decode: ${err.message}`);
        return;
      }
      if (e.topic === "/swarm/transforms") {
        // A robot's pose in the scene: its frame robot_<id> in world, where its entity is drawn.
        if (v.parent_frame_id !== "world" || !v.child_frame_id.startsWith("robot_")) {
          out.errors.push(`transform ${v.parent_frame_id} -> ${v.child_frame_id}`);
          return;
        }
        out.scene_poses.push([v.timestamp.sec * 1e9 + v.timestamp.nsec, Number(v.child_frame_id.slice(6)),
                              v.translation.x, v.translation.y, v.translation.z, yawOf(v.rotation)]);
      } else if (e.topic === "/swarm/scene") {
        for (const ent of v.entities) {
          if (ent.id === "arena") e.with_arena = (e.with_arena || 0) + 1;
          if (!ent.id.startsWith("robot_")) continue;
          e.robot_entities = (e.robot_entities || 0) + 1;
          const p = ent.cylinders[0].pose.position;
          // In its own frame, following it, drawn at the frame's origin.
          if (ent.frame_id !== ent.id || !ent.frame_locked || Math.hypot(p.x, p.y) > 1e-9)
            out.errors.push(`robot entity ${ent.id} in frame ${ent.frame_id}, locked ${ent.frame_locked}, at ${p.x}, ${p.y}`);
        }
      } else if (e.topic === "/swarm/status") {
        e.last = plain(v);
        if (v.phase === 2 || v.phase === 3) { out.finished = true; setTimeout(finish, 1000); }
      } else if (e.topic === "/swarm/ground_truth") {
        e.last = plain(v);
      }
    });
  });
}

// Subscribes to every channel, then stops reading its socket: the server must drop or throttle it.
// A paused socket sees no close either: resume() reads again once the others are done, and the
// close of a dropped connection then arrives at once.
function startSlow() {
  const ws = new WebSocket(url, ["foxglove.websocket.v1"]);
  const out = { local_port: null, paused: false, closed: null, closed_within_ms: null };
  let sub = 0, closed = null;
  const closedP = new Promise(r => { closed = r; });
  ws.on("open", () => { out.local_port = ws._socket.localPort; });
  ws.on("message", (data, binary) => {
    if (binary || out.paused) return;
    const m = JSON.parse(data.toString());
    if (m.op !== "advertise") return;
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: m.channels.map(c => ({ id: sub++, channelId: c.id })) }));
    out.paused = true;
    ws._socket.pause();  // from now on nothing is read
  });
  ws.on("close", code => { out.closed = code; closed(); });
  ws.on("error", () => {});
  return {
    async finish() {
      const t0 = Date.now();
      ws._socket.resume();
      await Promise.race([closedP, sleep(10000)]);
      if (out.closed !== null) out.closed_within_ms = Date.now() - t0;
      else ws.terminate();
      return out;
    },
  };
}

// Opens a raw WebSocket and collects its text messages until it closes or ms pass.
function rawSession(protocols, actions, ms) {
  return new Promise(resolve => {
    const ws = new WebSocket(url, protocols);
    const got = { opened: false, negotiated: null, statuses: [], messages: 0, channels: [], closed: null };
    const done = () => { got.channels = got.channels.length; resolve(got); };
    const timer = setTimeout(() => { ws.terminate(); done(); }, ms);
    ws.on("open", () => { got.opened = true; got.negotiated = ws.protocol; });
    ws.on("message", (data, binary) => {
      if (binary) { got.messages += 1; return; }
      const m = JSON.parse(data.toString());
      if (m.op === "status") got.statuses.push(m);
      if (m.op === "advertise") {
        got.channels.push(...m.channels);
        if (got.channels.length === m.channels.length) actions(ws, got);
      }
    });
    ws.on("close", code => { got.closed = code; clearTimeout(timer); done(); });
    ws.on("error", () => {});
  });
}

async function runBad() {
  const out = {};
  // An unknown subprotocol: a status, then close 1002.
  out.unknown_subprotocol = await new Promise(resolve => {
    const ws = new WebSocket(url, ["foxglove.websocket.v9"]);
    const got = { statuses: [], closed: null };
    const timer = setTimeout(() => { ws.terminate(); resolve(got); }, 5000);
    ws.on("message", d => { const m = JSON.parse(d.toString()); if (m.op === "status") got.statuses.push(m); });
    ws.on("close", code => { got.closed = code; clearTimeout(timer); resolve(got); });
    ws.on("error", e => { got.error = e.message; });
  });
  // Bad requests on a good connection: a status each; then it still works.
  out.bad_requests = await rawSession(["foxglove.websocket.v1"], (ws, got) => {
    ws.send("{not json");
    ws.send("x".repeat(100 * 1024));
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 999999 }] }));
    ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [42] }));
    ws.send(JSON.stringify({ op: "callService" }));
    ws.send(Buffer.from([1, 0, 0, 0, 0, 9, 9]));
    const scene = got.channels.find(c => c.topic === "/swarm/scene");
    setTimeout(() => ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 7, channelId: scene.id }] })), 200);
  }, 4000);
  // Over the frame limit (4 MiB): websocketpp drops the connection, the server goes on.
  out.oversized = await rawSession(["foxglove.sdk.v1"], ws => ws.send("y".repeat(5 * 1024 * 1024)), 5000);
  return out;
}

async function main() {
  const slowClient = slow ? startSlow() : null;
  const jobs = subprotocols.map(runClient);
  // The bad clients come once the run is under way.
  const badJob = bad ? sleep(1500).then(runBad) : Promise.resolve(null);
  const [clients, badOut] = await Promise.all([Promise.all(jobs), badJob]);
  const slowOut = slowClient ? await slowClient.finish() : null;
  // Exit only once stdout (a pipe: written asynchronously) has taken it all.
  process.stdout.write(JSON.stringify({ clients, slow: slowOut, bad: badOut }) + "\n", () => process.exit(0));
}

main().catch(e => { console.error(`foxglove_check: ${e.stack || e}`); process.exit(1); });
