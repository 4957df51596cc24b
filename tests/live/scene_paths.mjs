// The desired path that the /scene channel of a run.mcap draws, each time it changes, read with @mcap/core's
// indexed reader: prints JSON [[log time ns (string), [[x, z], ...]], ...] (scene (x, 0, z) is planar (x, y)).
// usage: node scene_paths.mjs WEB_DIR (absolute; its node_modules) RUN.MCAP
import { createRequire } from "node:module";
import fs from "node:fs";
const [web, file] = process.argv.slice(2);
const { McapIndexedReader } = createRequire(`${web}/package.json`)("@mcap/core");
const bytes = fs.readFileSync(file);
const readable = { size: async () => BigInt(bytes.length),
                   read: async (o, n) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(o), Number(n)) };
const reader = await McapIndexedReader.Initialize({ readable });
const changes = [];  // [log time ns, [[x, z], ...]] each time the scene's desired path changes
for await (const m of reader.readMessages({ topics: ["/scene"] })) {
  const e = JSON.parse(new TextDecoder().decode(m.data)).entities.find((x) => x.id === "desired_path");
  const pts = e ? e.lines[0].points.map((p) => [p.x, p.z]) : [];
  if (!changes.length || JSON.stringify(changes.at(-1)[1]) !== JSON.stringify(pts)) changes.push([String(m.logTime), pts]);
}
console.log(JSON.stringify(changes));
