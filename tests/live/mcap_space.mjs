// The 3-D half of mcap_check.mjs: a dimension: 3 run's messages (live::space_channels()) against its CSV files.
// Every value is printed from the same double as the CSV's, so all are compared exactly, the attitudes too: the
// quaternions of the state messages, the scene's bodies and the frames are tool.csv's (and a dynamic base's
// base.csv's) qw, qx, qy, qz; a kinematic base, which has no attitude columns, keeps the identity.

import { frameIdsEq, sceneHeaderEq } from "./mcap_shared.mjs";

export const spaceSchemas = ["tandem.ToolState3", "tandem.ToolTelemetry3", "tandem.BaseState3", "tandem.CableState3"];

const nodeCount = (cableRow) => Object.keys(cableRow).filter((h) => /^node\d+_z_m$/.test(h)).length;

// t, b, c: the step's rows of tool.csv, base.csv, cable.csv; first: tool.csv's first row; k: the step's index.
export function compareSpace({ eq, fail, num }, id, msg, t, b, c, first, k) {
  const at = (s) => `${s}[${k}]`;
  const xyzEq = (what, v, row, names) => ["x", "y", "z"].forEach((a, i) => eq(`${what}.${a}`, v[a], num(row[names[i]])));
  const axes = (f) => ["x", "y", "z"].map(f);
  const flag = (s) => s === "1";
  // The attitude {w, x, y, z} of a row: its qw..qz, or the identity for a kinematic base (no such columns).
  const attitude = (row) => (row.qw === undefined ? { w: 1, x: 0, y: 0, z: 0 } : { w: num(row.qw), x: num(row.qx), y: num(row.qy), z: num(row.qz) });
  const quatEq = (what, q, row) => {
    const want = attitude(row);
    for (const a of ["w", "x", "y", "z"]) eq(`${what}.${a}`, q[a], want[a]);
  };
  // step, t_s, position and attitude of a state message against its vehicle's row
  const stateEq = (vehicle, row) => {
    eq(at(`${vehicle}.step`), msg.step, num(row.step));
    eq(at(`${vehicle}.t_s`), msg.t_s, num(row.t_s));
    xyzEq(at(`${vehicle}.p_m`), msg.p_m, row, ["x_m", "y_m", "z_m"]);
    quatEq(at(`${vehicle}.attitude`), msg.attitude, row);
  };
  switch (id) {
    case 1:
      stateEq("tool", t);
      xyzEq(at("tool.p_desired_m"), msg.p_desired_m, t, ["xd_m", "yd_m", "zd_m"]);
      eq(at("tool.yaw_reference_rad"), msg.yaw_reference_rad, num(t.yaw_ref_rad));
      break;
    case 2:
      eq(at("telemetry.step"), msg.step, num(t.step));
      xyzEq(at("telemetry.error_m"), msg.error_m, t, ["ex_m", "ey_m", "ez_m"]);
      eq(at("telemetry.error_norm_m"), msg.error_norm_m, num(t.error_m));
      eq(at("telemetry.thrust_n"), msg.thrust_n, num(t.thrust_n));
      xyzEq(at("telemetry.torque_nm"), msg.torque_nm, t, axes((a) => `torque_${a}_nm`));
      xyzEq(at("telemetry.sigma_true"), msg.sigma_true_mps2, t, axes((a) => `sigma_${a}_true_mps2`));
      xyzEq(at("telemetry.sigma_hat"), msg.sigma_hat_mps2, t, axes((a) => `sigma_${a}_hat_mps2`));
      xyzEq(at("telemetry.catenary_tension_n"), msg.catenary_tension_n, t, axes((a) => `catenary_t${a}_n`));
      eq(at("telemetry.catenary_status"), msg.catenary_status, t.catenary_status);
      eq(at("telemetry.thrust_saturated"), msg.thrust_saturated, flag(t.thrust_saturated));
      eq(at("telemetry.torque_saturated"), msg.torque_saturated, flag(t.torque_saturated));
      eq(at("telemetry.tilt_clamped"), msg.tilt_clamped, flag(t.tilt_clamped));
      break;
    case 3:
      stateEq("base", b);
      xyzEq(at("base.v_mps"), msg.v_mps, b, ["vx_mps", "vy_mps", "vz_mps"]);
      if (b.omega_x_radps !== undefined) xyzEq(at("base.omega_radps"), msg.omega_radps, b, axes((a) => `omega_${a}_radps`));
      else for (const a of ["x", "y", "z"]) eq(at(`base.omega_radps.${a} (kinematic)`), msg.omega_radps[a], 0);
      break;
    case 4: {
      eq(at("cable.step"), msg.step, num(c.step));
      xyzEq(at("cable.force_on_base_n"), msg.force_on_base_n, c, axes((a) => `f${a}_on_base_n`));
      xyzEq(at("cable.force_on_tool_n"), msg.force_on_tool_n, c, axes((a) => `f${a}_on_tool_n`));
      eq(at("cable.status"), msg.status, c.status);
      eq(at("cable.nodes"), msg.nodes_m.length, nodeCount(c));
      msg.nodes_m.forEach((p, i) => xyzEq(at(`cable.node${i}`), p, c, axes((a) => `node${i}_${a}_m`)));
      // the forces also in tool.csv and base.csv
      xyzEq(at("cable.force_on_tool_n = tool.csv"), msg.force_on_tool_n, t, axes((a) => `cable_f${a}_on_tool_n`));
      xyzEq(at("cable.force_on_base_n = base.csv"), msg.force_on_base_n, b, axes((a) => `cable_f${a}_on_base_n`));
      break;
    }
    case 5: {
      const byId = Object.fromEntries(msg.entities.map((e) => [e.id, e]));
      sceneHeaderEq(eq, at, msg, t.t_s);
      if (!byId.base || !byId.tool || !byId.cable || !byId.desired || !byId.desired_path) return fail(at("scene: an entity is missing"));
      const bc = byId.base.cubes[0], tc = byId.tool.cubes[0];
      xyzEq(at("scene base"), bc.pose.position, b, ["x_m", "y_m", "z_m"]);
      quatEq(at("scene base orientation"), bc.pose.orientation, b);
      xyzEq(at("scene tool"), tc.pose.position, t, ["x_m", "y_m", "z_m"]);
      quatEq(at("scene tool orientation"), tc.pose.orientation, t);
      const line = byId.cable.lines[0];
      eq(at("scene cable type"), line.type, 0);  // LINE_STRIP
      eq(at("scene cable points"), line.points.length, nodeCount(c));
      line.points.forEach((p, i) => xyzEq(at(`scene cable point ${i}`), p, c, axes((a) => `node${i}_${a}_m`)));
      xyzEq(at("scene desired"), byId.desired.spheres[0].pose.position, t, ["xd_m", "yd_m", "zd_m"]);
      const path = byId.desired_path.lines[0].points;
      eq(at("scene desired path points"), path.length >= 2, true);
      xyzEq(at("scene desired path starts at the tool's start"), path[0], first, ["x_m", "y_m", "z_m"]);
      break;
    }
    case 6:
    case 7: {
      const v = id === 6 ? b : t;
      frameIdsEq(eq, at, msg, id);
      xyzEq(at(`tf ${msg.child_frame_id}`), msg.translation, v, ["x_m", "y_m", "z_m"]);
      quatEq(at(`tf ${msg.child_frame_id} rotation`), msg.rotation, v);
      break;
    }
    default:
      fail(`message on unexpected channel ${id}`);
  }
}
