// The live page's 3-D view of a dimension: 3 run (loaded by app.js only when the server says the run is 3-D):
// the /scene channel's foxglove.SceneUpdate drawn with three.js (the npm package, served by the ground station
// beside the page), in the run's own axes (x, y horizontal, z up): the base and the tool as the scene's boxes
// (0.6 × 0.6 × 0.12 m) turned by their attitude quaternions, an arrow along the tool's thrust axis (body z), the
// cable as a line through its nodes, the desired point and the desired path. Drag to turn the view about the
// vehicles, the wheel to go nearer or farther; the view follows the vehicles' midpoint.
import * as THREE from "./three.module.js";

const BODY_M = [0.6, 0.6, 0.12];  // the scene's box (common/io/src/live_scene.cpp)
const COLORS = { base: 0x9467bd, tool: 0x1f77b4, cable: 0x555555, desired: 0xff7f0e, ground: 0xd8dde3 };

export function createView(container) {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xffffff);
  container.appendChild(renderer.domElement);
  renderer.domElement.id = "view-3d-canvas";

  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 1.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(4, -6, 10);
  scene.add(sun);
  const grid = new THREE.GridHelper(40, 40, 0xb0b8c0, COLORS.ground);  // 1 m squares
  grid.rotation.x = Math.PI / 2;  // three's grid lies in x–z; the run's ground is x–y
  grid.name = "ground";
  scene.add(grid);
  const axes = new THREE.AxesHelper(1);  // x red, y green, z blue, at the world origin
  axes.name = "axes";
  scene.add(axes);

  const box = new THREE.BoxGeometry(...BODY_M);
  const body = (name, color) => {
    const m = new THREE.Mesh(box, new THREE.MeshLambertMaterial({ color }));
    m.name = name;
    m.visible = false;
    scene.add(m);
    return m;
  };
  const base = body("base", COLORS.base);
  const tool = body("tool", COLORS.tool);
  tool.add(new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(0, 0, 0), 0.8, COLORS.tool, 0.2, 0.12));
  const line = (name, color) => {
    const l = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color }));
    l.name = name;
    l.frustumCulled = false;
    scene.add(l);
    return l;
  };
  const cable = line("cable", COLORS.cable);
  const path = line("desired_path", COLORS.desired);
  const desired = new THREE.Mesh(new THREE.SphereGeometry(0.075, 16, 12), new THREE.MeshBasicMaterial({ color: COLORS.desired }));
  desired.name = "desired";
  desired.visible = false;
  scene.add(desired);

  // The camera orbits `target` (the vehicles' midpoint) at azimuth, elevation and distance.
  const camera = new THREE.PerspectiveCamera(40, 16 / 9, 0.05, 500);
  camera.up.set(0, 0, 1);
  const orbit = { azimuth: -Math.PI / 2 + 0.5, elevation: 0.35, distance: 18, target: new THREE.Vector3(2.5, 0, 2.5) };
  function place() {
    const c = Math.cos(orbit.elevation);
    camera.position.set(orbit.target.x + orbit.distance * c * Math.cos(orbit.azimuth),
                        orbit.target.y + orbit.distance * c * Math.sin(orbit.azimuth),
                        orbit.target.z + orbit.distance * Math.sin(orbit.elevation));
    camera.lookAt(orbit.target);
  }
  let frames = 0;
  function render() {
    place();
    renderer.render(scene, camera);
    ++frames;
  }
  const el = renderer.domElement;
  let drag = null;
  el.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY }; el.setPointerCapture(e.pointerId); });
  el.addEventListener("pointerup", (e) => { drag = null; el.releasePointerCapture(e.pointerId); });
  el.addEventListener("pointermove", (e) => {
    if (!drag) return;
    orbit.azimuth -= (e.clientX - drag.x) * 0.01;
    orbit.elevation = Math.min(1.5, Math.max(-1.5, orbit.elevation + (e.clientY - drag.y) * 0.01));
    drag = { x: e.clientX, y: e.clientY };
    render();
  });
  el.addEventListener("wheel", (e) => {
    e.preventDefault();
    orbit.distance = Math.min(200, Math.max(1, orbit.distance * Math.exp(e.deltaY * 0.001)));
    render();
  }, { passive: false });

  function setLine(l, points) {
    const a = new Float32Array(points.length * 3);
    points.forEach((p, i) => a.set([p.x, p.y, p.z], 3 * i));
    l.geometry.setAttribute("position", new THREE.BufferAttribute(a, 3));
    l.geometry.computeBoundingSphere();
  }
  const pose = (obj, p) => {
    obj.position.set(p.position.x, p.position.y, p.position.z);
    obj.quaternion.set(p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w);
    obj.visible = true;
  };
  let drawnNs = null;   // the time stamp of the scene drawn (a string of ns)
  let pathKey = "";
  let centred = false;

  /// Draws a /scene message (foxglove.SceneUpdate) stamped tNs.
  function draw(m, tNs) {
    const byId = Object.fromEntries(m.entities.map((e) => [e.id, e]));
    if (byId.base && byId.base.cubes.length) pose(base, byId.base.cubes[0].pose);
    if (byId.tool && byId.tool.cubes.length) pose(tool, byId.tool.cubes[0].pose);
    if (byId.cable && byId.cable.lines.length) setLine(cable, byId.cable.lines[0].points);
    if (byId.desired && byId.desired.spheres.length) {
      const p = byId.desired.spheres[0].pose.position;
      desired.position.set(p.x, p.y, p.z);
      desired.visible = true;
    }
    if (byId.desired_path && byId.desired_path.lines.length) {
      const pts = byId.desired_path.lines[0].points;
      const key = JSON.stringify(pts);
      if (key !== pathKey) { pathKey = key; setLine(path, pts); }
    }
    const mid = new THREE.Vector3().addVectors(base.position, tool.position).multiplyScalar(0.5);
    if (!centred) {
      orbit.target.copy(mid);
      orbit.distance = Math.max(8, 2.2 * base.position.distanceTo(tool.position));
      grid.position.set(Math.round(mid.x), Math.round(mid.y), 0);
      centred = true;
    } else {
      orbit.target.lerp(mid, 0.2);  // follow the vehicles, gently
    }
    drawnNs = tNs === undefined ? null : String(tNs);
    render();
  }

  function resize() {
    const w = Math.max(200, container.clientWidth - 4);
    const h = Math.round(Math.min(w * 0.55, 520));
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  }

  /// For the page's tests: what the scene holds, read back from its objects, and how much of the canvas is drawn.
  function state() {
    const gl = renderer.getContext();
    const xyz = (v) => [v.x, v.y, v.z];
    const wxyz = (q) => [q.w, q.x, q.y, q.z];
    const points = (l) => {
      const a = l.geometry.getAttribute("position");
      return a ? Array.from({ length: a.count }, (_, i) => [a.getX(i), a.getY(i), a.getZ(i)]) : [];
    };
    const obj = (name) => scene.getObjectByName(name);
    // Pixels of the drawing buffer (kept: preserveDrawingBuffer) that are not the white background.
    const probe = document.createElement("canvas");
    probe.width = 160; probe.height = 96;
    const g = probe.getContext("2d");
    g.drawImage(el, 0, 0, probe.width, probe.height);
    const px = g.getImageData(0, 0, probe.width, probe.height).data;
    let painted = 0;
    for (let i = 0; i < px.length; i += 4) if (px[i] < 250 || px[i + 1] < 250 || px[i + 2] < 250) ++painted;
    return {
      webgl: !!gl && !gl.isContextLost(), webgl2: typeof WebGL2RenderingContext !== "undefined" && gl instanceof WebGL2RenderingContext,
      revision: THREE.REVISION, frames, painted, pixels: probe.width * probe.height, t_ns: drawnNs,
      objects: scene.children.map((c) => c.name).filter((n) => n),
      tool: { visible: obj("tool").visible, position: xyz(obj("tool").position), attitude: wxyz(obj("tool").quaternion) },
      base: { visible: obj("base").visible, position: xyz(obj("base").position), attitude: wxyz(obj("base").quaternion) },
      cable: points(obj("cable")), desired: xyz(obj("desired").position), desiredPath: points(obj("desired_path")),
    };
  }

  resize();
  return { draw, resize, state, orbit, render };
}
