// shoal serve --foxglove checked by Foxglove's own client library (@foxglove/ws-protocol, pinned
// in package.json): connect with the foxglove.websocket.v1 subprotocol, hear serverInfo and the
// recording's channels advertised, subscribe, decode a SceneUpdate and the transforms, read the
// live parameters, set one and see the mission's revision move on /shoal/mission, have an invalid
// value refused with a status message, unsubscribe. Prints what it saw; exits non-zero on the
// first thing that is not as docs/console.md says.
// Usage: node client.js ws://127.0.0.1:PORT
"use strict";
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const url = process.argv[2];
const fail = (why) => { console.error("foxglove check FAILED: " + why); process.exit(1); };
setTimeout(() => fail("timed out"), 30000).unref();

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const decoder = new TextDecoder();
const channels = new Map();          // topic -> channel
const bySubscription = new Map();    // subscription id -> topic
const waiting = [];                  // {test, done}: resolved by the first event passing test
function next(test) { return new Promise((done) => waiting.push({ test, done })); }
function heard(event) {
  for (let k = 0; k < waiting.length; ++k) {
    if (waiting[k].test(event)) { waiting.splice(k, 1)[0].done(event); return; }
  }
}

client.on("error", (e) => fail("connection: " + e.message));
client.on("serverInfo", (info) => heard({ kind: "serverInfo", info }));
client.on("advertise", (list) => { for (const c of list) channels.set(c.topic, c); heard({ kind: "advertise" }); });
client.on("status", (s) => heard({ kind: "status", status: s }));
client.on("parameterValues", (p) => heard({ kind: "parameterValues", values: p }));
client.on("time", (t) => heard({ kind: "time", time: t.timestamp }));
client.on("message", (m) => {
  const topic = bySubscription.get(m.subscriptionId);
  const body = JSON.parse(decoder.decode(m.data));
  heard({ kind: "message", topic, body, logTime: m.timestamp });
});

function subscribe(topic) {
  const channel = channels.get(topic);
  if (!channel) fail(topic + " was not advertised");
  const id = client.subscribe(channel.id);
  bySubscription.set(id, topic);
  return id;
}

(async () => {
  const [{ info }] = await Promise.all([next((e) => e.kind === "serverInfo"), next((e) => e.kind === "advertise")]);
  console.log("serverInfo: " + info.name + ", capabilities " + info.capabilities.join(", "));
  if (!info.capabilities.includes("parameters") || !info.capabilities.includes("time")) fail("capabilities");
  console.log("channels:");
  for (const c of channels.values()) console.log("  " + c.id + " " + c.topic + " " + c.schemaName + " (" + c.encoding + ", " + c.schemaEncoding + ")");
  for (const topic of ["/shoal/mission", "/shoal/sample", "/shoal/log", "/shoal/tf", "/shoal/scene"]) {
    if (!channels.has(topic)) fail(topic + " missing");
  }
  if (channels.get("/shoal/scene").schemaName !== "foxglove.SceneUpdate") fail("scene schema");

  const mission = next((e) => e.kind === "message" && e.topic === "/shoal/mission");
  const entities = next((e) => e.kind === "message" && e.topic === "/shoal/scene" && e.body.entities.length > 1);
  const links = next((e) => e.kind === "message" && e.topic === "/shoal/scene" && e.body.entities.length === 1);
  const tf = next((e) => e.kind === "message" && e.topic === "/shoal/tf");
  const time = next((e) => e.kind === "time");
  subscribe("/shoal/mission");
  const sceneSubscription = subscribe("/shoal/scene");
  const tfSubscription = subscribe("/shoal/tf");

  const first = (await mission).body;
  console.log("mission: '" + first.mission.name + "' at revision " + first.revision);
  const scene = (await entities).body;
  const names = scene.entities.map((e) => e.id);
  console.log("SceneUpdate decoded: " + scene.entities.length + " entities (" + names.slice(0, 4).join(", ") + ", ...)");
  if (!names.includes("leader") || !names.includes("AUV1")) fail("the scene lacks the leader or AUV1");
  const hull = scene.entities.find((e) => e.id === "AUV1");
  console.log("  AUV1 in frame '" + hull.frame_id + "': " + Object.keys(hull).filter((k) => Array.isArray(hull[k]) && hull[k].length).join(", "));
  const line = (await links).body.entities[0];
  console.log("SceneUpdate decoded: links, " + line.lines[0].points.length / 2 + " segments");
  const transforms = (await tf).body.transforms;
  const auv1 = transforms.find((t) => t.child_frame_id === "AUV1");
  console.log("FrameTransforms decoded: " + transforms.length + " transforms; AUV1 at (" +
              ["x", "y", "z"].map((k) => auv1.translation[k].toFixed(2)).join(", ") + ") in " + auv1.parent_frame_id);
  console.log("server time: " + (await time).time + " ns");

  client.getParameters([], "all");
  const all = (await next((e) => e.kind === "parameterValues" && e.values.id === "all")).values.parameters;
  console.log("parameters: " + all.map((p) => p.name + "=" + p.value).join(", "));
  const kappa1 = all.find((p) => p.name === "controller.kappa1");
  if (!kappa1) fail("controller.kappa1 is not a parameter");
  if (!all.find((p) => p.name === "trigger.kappa4")) fail("trigger.kappa4 is not a parameter");

  const edited = next((e) => e.kind === "message" && e.topic === "/shoal/mission" && e.body.revision > first.revision);
  const applied = next((e) => e.kind === "status" && e.status.message.startsWith("setParameters applied"));
  const answered = next((e) => e.kind === "parameterValues" && e.values.id === "set");
  client.setParameters([{ name: "controller.kappa1", value: 0.25 }], "set");
  const after = (await answered).values.parameters;
  console.log("setParameters controller.kappa1 = 0.25: " + (await applied).status.message +
              "; parameterValues " + after.map((p) => p.name + "=" + p.value).join(", "));
  if (after[0].value !== 0.25) fail("the parameter did not take");
  const revision = (await edited).body;
  const kappa = revision.mission.controller.kappa1;
  console.log("/shoal/mission: change '" + revision.change + "', revision " + first.revision + " -> " + revision.revision +
              " at t = " + revision.t + " s, controller.kappa1 " + kappa);
  if (kappa !== 0.25) fail("the mission does not have it");

  // Both waits are set before asking: the two answers may arrive in one read.
  const refused = next((e) => e.kind === "status" && e.status.level === 2);
  const values = next((e) => e.kind === "parameterValues" && e.values.id === "bad");
  client.setParameters([{ name: "controller.kappa1", value: -1 }], "bad");
  const why = (await refused).status.message;
  const kept = (await values).values.parameters;
  console.log("setParameters controller.kappa1 = -1: status error \"" + why + "\"; value stays " + kept[0].value);
  if (kept[0].value !== 0.25 || !why.includes("controller.kappa1")) fail("the refusal");
  const unknown = next((e) => e.kind === "status" && e.status.level === 2);
  client.setParameters([{ name: "time.step", value: 0.02 }], "step");
  console.log("setParameters time.step: status error \"" + (await unknown).status.message + "\"");

  client.unsubscribe(sceneSubscription);
  client.unsubscribe(tfSubscription);
  await new Promise((done) => setTimeout(done, 500));
  let late = 0;
  const count = (m) => { if (m.subscriptionId === sceneSubscription || m.subscriptionId === tfSubscription) ++late; };
  client.on("message", count);
  await new Promise((done) => setTimeout(done, 1000));
  if (late > 0) fail(late + " messages after unsubscribing");
  console.log("unsubscribed: no scene or transforms for 1 s");
  client.close();
  console.log("foxglove check: OK");
  process.exit(0);
})().catch((e) => fail(e.stack || String(e)));
