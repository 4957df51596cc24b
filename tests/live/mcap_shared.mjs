// What mcap_check.mjs checks alike in planar and 3-D runs: the scene's entities and time, the frames' ids.

// The scene of step k: its entities in order, each in "world", at the time of the step's t_s (tool.csv's text).
export function sceneHeaderEq(eq, at, msg, t_s) {
  eq(at("scene entities"), msg.entities.map((e) => e.id).join(","), "base,tool,cable,desired,desired_path");
  for (const e of msg.entities) eq(at(`scene ${e.id} frame`), e.frame_id, "world");
  const stamp = msg.entities[0]?.timestamp ?? { sec: -1, nsec: 0 };
  eq(at("scene time"), BigInt(stamp.sec) * 1000000000n + BigInt(stamp.nsec), BigInt(Math.round(Number(t_s) * 1e9)));
}

// A frame transform on channel 6 (world -> base) or 7 (world -> tool).
export function frameIdsEq(eq, at, msg, id) {
  eq(at("tf parent"), msg.parent_frame_id, "world");
  eq(at("tf child"), msg.child_frame_id, id === 6 ? "base" : "tool");
}
