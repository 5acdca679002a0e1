// One Foxglove client for scripts/bench-foxglove.sh: subscribes to the given topics for SECONDS
// and prints, as one JSON line, the messages a second and megabytes a second it received.
// Usage: node bench-client.js ws://127.0.0.1:PORT SECONDS /shoal/scene /shoal/tf ...
"use strict";
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const [url, seconds, ...topics] = process.argv.slice(2);
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const counts = {};
const bySubscription = new Map();
let started = null;
client.on("error", (e) => { console.error("bench client: " + e.message); process.exit(1); });
client.on("advertise", (channels) => {
  for (const c of channels) {
    if (!topics.includes(c.topic)) continue;
    bySubscription.set(client.subscribe(c.id), c.topic);
    counts[c.topic] = { messages: 0, bytes: 0 };
  }
  started = Date.now();
  setTimeout(() => {
    const wall = (Date.now() - started) / 1000;
    const out = {};
    for (const [topic, c] of Object.entries(counts)) {
      out[topic] = { per_second: +(c.messages / wall).toFixed(2), mb_per_second: +(c.bytes / wall / 1e6).toFixed(2) };
    }
    console.log(JSON.stringify(out));
    client.close();
    process.exit(0);
  }, Number(seconds) * 1000);
});
client.on("message", (m) => {
  const c = counts[bySubscription.get(m.subscriptionId)];
  if (c) { c.messages += 1; c.bytes += m.data.byteLength; }
});
